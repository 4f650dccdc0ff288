// A digest of every row's full-precision state (herd/state_digest.hpp).
#include "herd/state_digest.hpp"

#include <cstdio>
#include <cstdlib>

namespace herd {

void StateDigest::bytes(const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h_ ^= p[i];
    h_ *= 1099511628211ull;  // the FNV-1a 64 prime
  }
}

void StateDigest::add(const WorldModel& world, Phase phase, std::size_t waypoint) {
  const std::uint64_t tick = world.tick(), w = waypoint;
  const double t = world.t();
  const auto p = static_cast<std::int32_t>(phase);
  bytes(&tick, sizeof tick);
  bytes(&t, sizeof t);
  bytes(&p, sizeof p);
  bytes(&w, sizeof w);
  for (int id = 0; id <= world.sheep_count(); ++id) {
    const Vec2 at = world.position(id);
    const double xy[2] = {at.x(), at.y()};
    bytes(xy, sizeof xy);
  }
}

std::string StateDigest::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
  return buf;
}

bool StateDigest::parse(const std::string& text, std::uint64_t& value) {
  if (text.size() != 16 || text.find_first_not_of("0123456789abcdef") != std::string::npos) return false;
  value = std::strtoull(text.c_str(), nullptr, 16);
  return true;
}

}  // namespace herd
