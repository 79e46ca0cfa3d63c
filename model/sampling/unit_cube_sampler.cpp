#include "model/sampling/unit_cube_sampler.hpp"

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

namespace foldhand::model::inline sampling {
namespace {

uint32_t reverse_bits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// Burley's improved Laine–Karras permutation: each output bit depends only on the same and
// lower input bits, which on bit-reversed values is a nested uniform scramble.
uint32_t laine_karras(uint32_t x, uint32_t seed) {
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return x;
}

uint32_t owen_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits(laine_karras(reverse_bits(x), seed));
}

constexpr double kTwoPow32 = 4294967296.0;
constexpr double kTwoPowMinus32 = 1.0 / kTwoPow32;
constexpr double kTwoPowMinus53 = 1.0 / 9007199254740992.0;

// Scrambles n Gray-code states (bit-reversed coordinates) into doubles in (0, 1): out[k] =
// (reverse(LK(state[k], seed[k])) + 1/2)·2^−32, owen_scramble's operations as one loop without
// branches over arrays (the two functions inline), which GCC vectorises (eight lanes with AVX2,
// whose 32-bit multiplies and shifts give the same bits as the scalar code; the default clone
// keeps SSE2). The conversion goes through int32: (double)(int32)(x − 2^31) + 2^31 is x exactly.
__attribute__((target_clones("avx2", "default"))) void scramble_to_unit(const uint32_t* state,
                                                                        const uint32_t* seed,
                                                                        size_t n, double* out) {
  for (size_t k = 0; k < n; ++k) {
    const uint32_t x = reverse_bits(laine_karras(state[k], seed[k]));
    const auto centred = static_cast<int32_t>(x ^ 0x80000000u);
    out[k] = (static_cast<double>(centred) + 2147483648.5) * kTwoPowMinus32;
  }
}

// out[k] = (splitmix64(key ^ splitmix64(base + offset[k])) >> 11)·2^−53, as one loop GCC vectorises
// (its AVX2 clone builds the 64-bit products from 32-bit ones; the same bits). The 53-bit integer
// goes to double in two exact halves, because AVX2 has no 64-bit integer conversion: each half
// below 2^32 is read off the mantissa of 2^52 + half, and hi·2^32 + lo < 2^53 is exact.
__attribute__((target_clones("avx2", "default"))) void random_to_unit(uint64_t base,
                                                                      const uint64_t* offset,
                                                                      uint64_t key, size_t n,
                                                                      double* out) {
  constexpr uint64_t kExp52 = 0x4330000000000000ull;  // the bits of 2^52
  constexpr double kTwo52 = 4503599627370496.0;
  for (size_t k = 0; k < n; ++k) {
    const uint64_t r = splitmix64(key ^ splitmix64(base + offset[k])) >> 11;
    double hi, lo;
    const uint64_t hb = kExp52 | (r >> 32), lb = kExp52 | (r & 0xffffffffull);
    std::memcpy(&hi, &hb, sizeof hi);
    std::memcpy(&lo, &lb, sizeof lo);
    out[k] = ((hi - kTwo52) * kTwoPow32 + (lo - kTwo52)) * kTwoPowMinus53;
  }
}

}  // namespace

SamplerKind parse_sampler_kind(const std::string& name) {
  if (name == "sobol") return SamplerKind::kSobol;
  if (name == "random") return SamplerKind::kRandom;
  throw std::invalid_argument("unknown sampler '" + name + "' (expected sobol or random)");
}

const char* sampler_kind_name(SamplerKind kind) {
  return kind == SamplerKind::kSobol ? "sobol" : "random";
}

namespace {

// Sobol' point m is the XOR of the direction numbers v_b over the set bits b of its Gray code
// m ^ (m >> 1) (Boost's engine, like Joe–Kuo's, runs in Gray-code order). Point 1 is v_0 and
// point 2^j is v_j ^ v_{j−1}, so the v_j are read off Boost's engine at those 32 points. They
// depend on the dimension count only, so they are computed once per count.
std::vector<uint32_t> reversed_directions(int dims) {
  static std::mutex mutex;
  static std::map<int, std::vector<uint32_t>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(dims);
  if (it != cache.end()) return it->second;
  std::vector<uint32_t> v(32 * static_cast<size_t>(dims));
  boost::random::sobol_engine<uint32_t, 32> engine(static_cast<std::size_t>(dims));
  std::vector<uint32_t> prev(static_cast<size_t>(dims), 0);
  for (int j = 0; j < 32; ++j) {
    engine.seed((uint64_t(1) << j) - 1);  // seed(k) stands at point k + 1
    for (int d = 0; d < dims; ++d) {
      const uint32_t x = engine();
      const uint32_t vj = x ^ prev[static_cast<size_t>(d)];
      prev[static_cast<size_t>(d)] = vj;
      v[32 * static_cast<size_t>(d) + static_cast<size_t>(j)] = reverse_bits(vj);
    }
  }
  return cache.emplace(dims, std::move(v)).first->second;
}

}  // namespace

UnitCubeSampler::UnitCubeSampler(SamplerKind kind, int dims, uint64_t seed, uint64_t stream)
    : kind_(kind), dims_(dims), seed_(seed), stream_(stream) {
  if (dims < 1) throw std::invalid_argument("sampler: dims must be ≥ 1");
  for (int d = 0; d < dims; ++d) {
    scramble_seed_.push_back(static_cast<uint32_t>(
        splitmix64(splitmix64(seed ^ splitmix64(stream + 0x51ull)) + static_cast<uint64_t>(d)) >>
        32));
  }
  if (kind == SamplerKind::kSobol) direction_ = reversed_directions(dims);
}

void UnitCubeSampler::fill(uint64_t begin, uint64_t count, double* out) const {
  // Sobol': the Gray-code recurrence run directly on bit-reversed coordinates, so the Owen
  // scramble reverse(LK(reverse(x))) needs one reversal, not two, and no engine call per
  // coordinate (issue 18: 69 → 47 instructions a coordinate, callgrind on `table1`). Past 2^32
  // points, Boost's engine.
  if (kind_ == SamplerKind::kSobol && begin + count <= (uint64_t(1) << 32)) {
    const auto D = static_cast<size_t>(dims_);
    std::vector<uint32_t> state(D, 0);
    const uint64_t g = begin ^ (begin >> 1);
    for (size_t d = 0; d < D; ++d)
      for (int b = 0; b < 32; ++b)
        if ((g >> b) & 1) state[d] ^= direction_[32 * d + static_cast<size_t>(b)];
    // Points in groups of kGroup: the recurrence (sequential, a few XORs a coordinate) writes the
    // group's states in the output's layout, then one vectorised pass scrambles and converts
    // them, the per-dimension seeds laid out alike.
    constexpr size_t kGroup = 64;
    std::vector<uint32_t> states(kGroup * D), seeds(kGroup * D);
    for (size_t i = 0; i < kGroup; ++i)
      for (size_t d = 0; d < D; ++d) seeds[i * D + d] = scramble_seed_[d];
    for (uint64_t g0 = 0; g0 < count; g0 += kGroup) {
      const uint64_t m = std::min<uint64_t>(kGroup, count - g0);
      for (uint64_t j = 0; j < m; ++j) {
        const uint64_t i = g0 + j;
        if (i > 0) {
          const int c = __builtin_ctzll(begin + i);  // gray(m) = gray(m − 1) ^ 2^ctz(m)
          for (size_t d = 0; d < D; ++d) state[d] ^= direction_[32 * d + static_cast<size_t>(c)];
        }
        for (size_t d = 0; d < D; ++d) states[j * D + d] = state[d];
      }
      scramble_to_unit(states.data(), seeds.data(), m * D, out + g0 * D);
    }
    return;
  }
  if (kind_ == SamplerKind::kSobol) {
    fill_by_boost_engine(begin, count, out);
    return;
  }
  const uint64_t key = splitmix64(seed_ ^ splitmix64(stream_ * 0x2545f4914f6cdd1dull + 1));
  // Coordinate (i, d) hashes the counter (begin + i)·64 + d. In a group of points starting at
  // index b the counters are b·64 + offset[k], offset[j·D + d] = j·64 + d laid out as the output,
  // so one vectorised pass does a group (random_to_unit).
  constexpr uint64_t kGroup = 64;
  const auto D = static_cast<uint64_t>(dims_);
  std::vector<uint64_t> offset(kGroup * D);
  for (uint64_t j = 0; j < kGroup; ++j)
    for (uint64_t d = 0; d < D; ++d) offset[j * D + d] = j * 64 + d;
  for (uint64_t g0 = 0; g0 < count; g0 += kGroup) {
    const uint64_t m = std::min(kGroup, count - g0);
    random_to_unit((begin + g0) * 64, offset.data(), key, m * D, out + g0 * D);
  }
}

void UnitCubeSampler::fill_by_boost_engine(uint64_t begin, uint64_t count, double* out) const {
  if (kind_ != SamplerKind::kSobol) {
    fill(begin, count, out);  // the counter-based generator has no engine
    return;
  }
  {
    // Boost's engine starts after the origin: seed(k) positions it at Sobol' point k + 1 (and a
    // fresh engine at point 1). Points 0 … 2^m − 1, the ones that form a (0, m, s)-net, need the
    // origin first, so index 0 is the zero vector and index i > 0 comes from seed(i − 1).
    boost::random::sobol_engine<uint32_t, 32> engine(static_cast<std::size_t>(dims_));
    uint64_t i = 0;
    if (begin == 0 && count > 0) {
      for (int d = 0; d < dims_; ++d) {
        const uint32_t x = owen_scramble(0u, scramble_seed_[static_cast<size_t>(d)]);
        out[d] = (static_cast<double>(x) + 0.5) / kTwoPow32;
      }
      i = 1;  // the fresh engine already stands at point 1
    } else if (begin > 0) {
      engine.seed(begin - 1);
    }
    for (; i < count; ++i)
      for (int d = 0; d < dims_; ++d) {
        const uint32_t x = owen_scramble(engine(), scramble_seed_[static_cast<size_t>(d)]);
        out[i * dims_ + d] = (static_cast<double>(x) + 0.5) / kTwoPow32;
      }
  }
}

}  // namespace foldhand::model::inline sampling
