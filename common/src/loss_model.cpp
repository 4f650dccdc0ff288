// Loss and delay of messages on faulty links, drawn from a counter-based generator: every decision
// is a hash of (seed, what the message is), never of how many draws came before it, so the same
// message meets the same fate in every run whatever the thread interleaving.
#include "herd/loss_model.hpp"

namespace herd {

namespace {

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;  // 2^64 / phi, odd

// splitmix64 (Steele, Lea, Flood 2014): one step of the Weyl sequence, then the finaliser
// (variant 13 of Stafford's mix). A bijection of 64-bit words with full avalanche.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += kGolden;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// FNV-1a, 64 bits, over the bytes of s.
constexpr std::uint64_t fnv1a(const char* s, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(s[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t fnv1a(const std::string& s) { return fnv1a(s.data(), s.size()); }

// Domain tags, so that draws of different kinds never share a key.
constexpr std::uint64_t kTransition = fnv1a("transition", 10);              // data: Gilbert-Elliott chain step
constexpr std::uint64_t kOther = fnv1a("other", 5);                         // other messages: loss
constexpr std::uint64_t kOtherTransition = fnv1a("other-transition", 16);   // other messages: chain step
constexpr std::uint64_t kDelay = fnv1a("delay", 5);                         // delays

// How many sequence numbers back a stream remembers its chain state, for retransmissions.
constexpr std::uint64_t kRecent = 4096;

}  // namespace

// mix(a, b) = splitmix64(a ^ golden * b). Multiplying by the odd golden constant spreads b over
// all 64 bits (a bijection, so for a fixed a distinct b give distinct inputs), the XOR folds it
// into a, and splitmix64 avalanches the result. Keys are built by chaining: mix(mix(seed, x), y).
std::uint64_t mix(std::uint64_t a, std::uint64_t b) { return splitmix64(a ^ (kGolden * b)); }

std::uint64_t mix(const std::string& s, std::uint64_t b) { return mix(fnv1a(s), b); }

// The top 53 bits as a multiple of 2^-53: uniform on [0, 1), never 1.
double to_unit(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

LinkModel::LinkModel(const LinkFault& fault, std::uint64_t seed) : fault_(fault), seed_(seed) {}

bool LinkModel::lose(bool bad, double u) const {
  switch (fault_.loss.model) {
    case LossSpec::Model::None: return false;
    case LossSpec::Model::Bernoulli: return u < fault_.loss.p_loss;
    case LossSpec::Model::GilbertElliott: return u < (bad ? fault_.loss.loss_in_bad : fault_.loss.loss_in_good);
  }
  return false;
}

// The Gilbert-Elliott state at `sequence` of `stream`. The chain starts good before sequence 1
// and takes one step per sequence number, the step to k drawn from (seed, stream, k): so the
// state at k does not depend on which sequence numbers arrived, or in what order, as long as k
// is within the last kRecent sequence numbers seen (older ones count as good).
bool LinkModel::bad_at(std::uint64_t stream, std::uint64_t sequence) {
  Chain& c = chains_[stream];
  if (sequence <= c.last_sequence) {
    const auto it = c.recent.find(sequence);
    return it != c.recent.end() && it->second;
  }
  const std::uint64_t base = mix(seed_, stream);
  for (std::uint64_t k = c.last_sequence + 1; k <= sequence; ++k) {
    const double u = to_unit(mix(kTransition, mix(base, k)));
    c.bad = c.bad ? !(u < fault_.loss.r) : (u < fault_.loss.p);
    if (sequence - k < kRecent) c.recent[k] = c.bad;
  }
  c.last_sequence = sequence;
  while (!c.recent.empty() && c.recent.begin()->first + kRecent <= sequence) c.recent.erase(c.recent.begin());
  return c.bad;
}

bool LinkModel::drop_data(std::uint64_t stream, std::uint64_t sequence, std::uint32_t attempt) {
  if (fault_.loss.model == LossSpec::Model::None) return false;
  const bool bad = fault_.loss.model == LossSpec::Model::GilbertElliott && bad_at(stream, sequence);
  const double u = to_unit(mix(mix(mix(seed_, stream), sequence), attempt));
  return lose(bad, u);
}

bool LinkModel::drop_other() {
  if (fault_.loss.model == LossSpec::Model::None) return false;
  const std::uint64_t n = counter_++;
  if (fault_.loss.model == LossSpec::Model::GilbertElliott) {
    const double t = to_unit(mix(kOtherTransition, mix(seed_, n)));
    other_bad_ = other_bad_ ? !(t < fault_.loss.r) : (t < fault_.loss.p);
  }
  return lose(other_bad_, to_unit(mix(kOther, mix(seed_, n))));
}

double LinkModel::delay_ms(std::uint64_t key) {
  if (fault_.delay_ms <= 0.0) return 0.0;
  if (fault_.jitter_ms <= 0.0) return fault_.delay_ms;
  const double u = to_unit(mix(kDelay, mix(seed_, key)));
  return fault_.delay_ms + fault_.jitter_ms * (2.0 * u - 1.0);
}

std::uint64_t link_seed(std::uint64_t plan_seed, const std::string& sender, const std::string& receiver) {
  return mix(mix(mix(plan_seed, 0x68657264ULL /* "herd" */), fnv1a(sender)), fnv1a(receiver));
}

}  // namespace herd
