#pragma once
/// Writing a file so that readers never see a partial one: everything goes to a temporary file
/// in the destination's folder, which is renamed over the destination only on success (rename
/// within one file system is atomic). A write that fails, throws, or is abandoned removes the
/// temporary file and leaves the destination as it was.
///
/// Threading: an AtomicFile is used by one thread at a time.

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace mgcd::io {

/// Throws Error when `path` exists and `overwrite` is false, naming the file.
void check_writable(const std::filesystem::path& path, bool overwrite);

/// Removes from `dir` (not its subfolders) the temporary files of AtomicFile writers that were
/// killed mid-write: ".NAME.tmp.PID.N" whose process PID no longer runs. Those of running
/// processes stay. Returns how many were removed; a folder that cannot be read removes none.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

class AtomicFile {
 public:
  /// Creates the temporary file beside `path` (binary mode). Throws Error when `path` exists and
  /// `overwrite` is false, or when the temporary file cannot be created.
  AtomicFile(std::filesystem::path path, bool overwrite);
  ~AtomicFile();  ///< Removes the temporary file unless commit() succeeded.
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The stream to write the contents to. Failures are checked by finish()/commit().
  [[nodiscard]] std::ostream& stream() noexcept { return out_; }
  void write(const void* data, std::size_t bytes);
  void write(std::string_view text) { write(text.data(), text.size()); }

  /// Flushes and closes the temporary file; throws Error if any write failed. Idempotent.
  void finish();
  /// finish(), then renames the temporary file over the destination (checking `overwrite`
  /// again). Throws Error on failure, after removing the temporary file.
  void commit();
  /// Removes the temporary file now; the destination is untouched.
  void discard() noexcept;

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] const std::filesystem::path& temp_path() const noexcept { return temp_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool overwrite_ = false;
  bool finished_ = false;
  bool done_ = false;  ///< Committed or discarded: nothing left to clean up.
};

}  // namespace mgcd::io
