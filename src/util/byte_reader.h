// A bounds-checked cursor over bytes, shared by the binary readers (checkpoints' StateReader,
// the cache's frames): every read checks the length that is left, so a short or damaged file
// gives an InputError naming it instead of a read past the end.
#pragma once

#include <cstddef>
#include <cstring>
#include <string>
#include <utility>

#include "util/error.h"

namespace pba {

class ByteReader {
 public:
  // `bytes` is viewed, not copied; `short_error` is the InputError's text when it runs out.
  ByteReader(const std::string& bytes, std::string short_error)
      : b_(bytes), short_error_(std::move(short_error)) {}
  ByteReader(std::string&&, std::string) = delete;  // a temporary would dangle

  // Copies the next n bytes into dst.
  void take(void* dst, std::size_t n) {
    if (n > left()) too_short();
    if (n == 0) return;  // an empty vector's data() may be null, which memcpy must not get
    std::memcpy(dst, b_.data() + at_, n);
    at_ += n;
  }
  std::size_t left() const { return b_.size() - at_; }
  bool done() const { return at_ == b_.size(); }
  [[noreturn]] void too_short() const { throw InputError(short_error_); }

 private:
  const std::string& b_;
  std::string short_error_;
  std::size_t at_ = 0;
};

}  // namespace pba
