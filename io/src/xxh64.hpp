#pragma once
// XXH64 (seed 0), computed incrementally: the checkpoint's checksum, from libxxhash. Internal
// to mgcd::io.

#include <cstddef>
#include <cstdint>
#include <memory>

namespace mgcd::io::detail {

class Xxh64 {
 public:
  Xxh64();
  ~Xxh64();
  Xxh64(Xxh64&&) noexcept;
  Xxh64& operator=(Xxh64&&) noexcept;
  void update(const void* data, std::size_t bytes) noexcept;
  /// The hash of every byte given so far (the state goes on).
  [[nodiscard]] std::uint64_t digest() const noexcept;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mgcd::io::detail
