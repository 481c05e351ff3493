// Output files are written under a temporary name in the target's directory and renamed when
// complete, so a failed or interrupted write never leaves a file under the final path.
#pragma once

#include <string>

namespace pba {

// "<dir>/.<name>.partial-<pid>" for "<dir>/<name>".
std::string temporary_path_for(const std::string& path);

// The temporary file of one output: named by temporary_path_for, registered with the signal
// handlers (util/interrupt.h) so an abrupt end removes it too, removed by the destructor unless
// commit() renamed it into place. The first one in a directory also removes the temporaries
// that processes which no longer run left there (".NAME.partial-PID" with PID gone).
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string final_path);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::string& path() const { return temp_; }
  const std::string& final_path() const { return final_; }
  // rename(temporary, final); InternalError naming both on failure (the temporary is removed).
  void commit();

 private:
  std::string final_, temp_;
  int slot_ = -1;
  bool committed_ = false;
};

// Removes ".NAME.partial-PID" files in `dir` whose process no longer exists; returns how many.
int remove_stale_temporaries(const std::string& dir);

// Throws InputError naming `path` if its directory does not exist or is not a directory, or if
// `path` itself is a directory.
void check_output_directory(const std::string& path);

// rename(from, to), atomic on POSIX; InternalError naming both on failure.
void commit_temporary(const std::string& from, const std::string& to);

// Removes `path` if present; never throws (used from destructors).
void remove_quietly(const std::string& path) noexcept;

// The exception for an output file that cannot be created: InternalError (exit 1) when the disk
// or its inodes are full or a quota is exceeded (ENOSPC, EDQUOT, EFBIG), InputError (exit 2,
// the user named an unusable path) otherwise.
[[noreturn]] void throw_cannot_create(const std::string& what, int error_number);

}  // namespace pba
