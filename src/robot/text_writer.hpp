// Bounded append-only writer into a caller buffer (private to the robot stage).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>

namespace seamtrack::robot::detail {

class TextWriter {
public:
  explicit TextWriter(std::span<char> out) noexcept : out_(out) {}
  TextWriter& put(std::string_view s) noexcept {
    if (ok_ && s.size() <= out_.size() - len_) {
      std::memcpy(out_.data() + len_, s.data(), s.size());
      len_ += s.size();
    } else {
      ok_ = false;
    }
    return *this;
  }
  TextWriter& put(char c) noexcept { return put(std::string_view(&c, 1)); }
  TextWriter& put_int(std::int64_t v) noexcept { return put_fixed(v, 0); }
  // scaled / 10^decimals, printed with exactly `decimals` digits after the point.
  TextWriter& put_fixed(std::int64_t scaled, int decimals) noexcept {
    char tmp[32];
    int n = 0;
    const bool neg = scaled < 0;
    std::uint64_t u = neg ? 0 - static_cast<std::uint64_t>(scaled) : static_cast<std::uint64_t>(scaled);
    for (int i = 0; i < decimals; ++i, u /= 10) tmp[n++] = char('0' + u % 10);
    if (decimals > 0) tmp[n++] = '.';
    do {
      tmp[n++] = char('0' + u % 10);
      u /= 10;
    } while (u != 0);
    if (neg) tmp[n++] = '-';
    for (int i = n - 1; i >= 0; --i) put(tmp[i]);
    return *this;
  }
  bool ok() const noexcept { return ok_; }
  std::size_t size() const noexcept { return ok_ ? len_ : 0; }

private:
  std::span<char> out_;
  std::size_t len_ = 0;
  bool ok_ = true;
};

}  // namespace seamtrack::robot::detail
