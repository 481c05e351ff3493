// pba command line: thin; all logic lives in the library.
#include <cstdio>

int main() {
  std::puts("pba: not yet wired");
  return 0;
}
