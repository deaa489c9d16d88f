#pragma once
// SIMD lanes for the hot loops of the superpixel module.
//
// Hot loops walk their data in blocks of kSlicLanes = 8 consecutive values ("logical lanes") and
// keep one accumulator per logical lane, so every sum has one fixed order. A kernel is a template
// on the native vector width W: SlicVec<W>::F holds W floats and a block is kParts = 8 / W of
// them. The kernels are compiled twice, W = 8 inside REEFMAP_SLIC_AVX2 functions (AVX2, chosen at
// run time by SlicUseAvx2) and W = 4 for the SSE2 baseline; both do the same IEEE operations in
// the same order (AVX2 has no fused multiply-add), so they give bit-identical results. No -march
// flag is needed. Kernels and their helpers are REEFMAP_SLIC_INLINE, so that they take the
// instruction set of the function they are expanded into.
//
// Vector values use the GCC/Clang vector extensions: arithmetic, comparisons (giving masks of −1 /
// 0 per lane) and `mask ? a : b` act lane by lane. Blocks may read up to kSlicLanes − 1 values
// past the end of a range: the arrays they read are padded (kSlicPlanePadding), and lanes past
// the end are masked out with LaneMask.

#include <cstdint>
#include <cstring>
#include <type_traits>

// Vector values are passed between inlined helpers only; the ABI note is about calls between
// translation units compiled for different instruction sets, which never happen.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpsabi"
#elif defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

#define REEFMAP_SLIC_INLINE inline __attribute__((always_inline))

#if defined(__x86_64__)
#define REEFMAP_SLIC_HAVE_AVX2 1
#define REEFMAP_SLIC_AVX2 __attribute__((target("avx2")))
#else
#define REEFMAP_SLIC_HAVE_AVX2 0
#endif

namespace reefmap::slic_internal {

inline constexpr int kSlicLanes = 8;

// Chunks of the parallel loops (ParallelFor, core/parallelism.h): image rows and seeds. Small
// enough that a thread which joins late still finds work, large enough that handing out a chunk
// costs nothing next to it.
inline constexpr int kSlicRowGrain = 8;
inline constexpr int kSlicSeedGrain = 64;

template <int W>
struct SlicVec {
  static_assert(kSlicLanes % W == 0, "a block is a whole number of vectors");
  static constexpr int kParts = kSlicLanes / W;
  typedef float F __attribute__((vector_size(W * sizeof(float))));
  typedef std::int32_t I __attribute__((vector_size(W * sizeof(std::int32_t))));
  typedef std::uint32_t U __attribute__((vector_size(W * sizeof(std::uint32_t))));
};

// True when the AVX2 kernels are wanted (SlicOptions::use_avx2) and this CPU can run them.
inline bool SlicUseAvx2(bool wanted) {
#if REEFMAP_SLIC_HAVE_AVX2
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  return wanted && has_avx2;
#else
  return false;
#endif
}

// The vector at p (any alignment).
template <typename V, typename T>
REEFMAP_SLIC_INLINE V Load(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <typename V, typename T>
REEFMAP_SLIC_INLINE void Store(const V& v, T* p) {
  std::memcpy(p, &v, sizeof v);
}

// Every lane set to `value`. Written so that GCC emits one broadcast: for integers as a sum
// with a zero vector (exact), for floats as an initialiser list (adding +0.0 would turn −0.0
// into +0.0).
template <typename V, typename T>
REEFMAP_SLIC_INLINE V Splat(T value) {
  constexpr int W = sizeof(V) / sizeof(T);
  static_assert(W == 4 || W == 8, "vectors of 4 or 8 lanes");
  if constexpr (std::is_integral_v<T>) {
    return V{} + value;
  } else if constexpr (W == 4) {
    return V{value, value, value, value};
  } else {
    return V{value, value, value, value, value, value, value, value};
  }
}

// −1 in lanes 0 … remaining − 1, 0 in the others: W entries of a table of kSlicLanes −1s then
// kSlicLanes 0s.
inline constexpr std::int32_t kSlicLaneMaskTable[2 * kSlicLanes] = {-1, -1, -1, -1, -1, -1, -1, -1,
                                                                    0,  0,  0,  0,  0,  0,  0,  0};
template <int W>
REEFMAP_SLIC_INLINE typename SlicVec<W>::I LaneMask(int remaining) {
  const int on = remaining < 0 ? 0 : (remaining > W ? W : remaining);
  return Load<typename SlicVec<W>::I>(kSlicLaneMaskTable + kSlicLanes - on);
}

// Unsigned lanes below 2^31 as floats.
template <int W>
REEFMAP_SLIC_INLINE typename SlicVec<W>::F ToFloat(const typename SlicVec<W>::U& v) {
  return __builtin_convertvector(reinterpret_cast<typename SlicVec<W>::I>(v),
                                 typename SlicVec<W>::F);
}

// a < b ? a : b and a > b ? a : b, lane by lane. Written as selects, GCC reuses the comparison of
// a neighbouring select and blends, which SSE2 does in three instructions; for 4 lanes these are
// one MINPS / MAXPS, whose definition this is (NaN and signed zeros included). With 8 lanes (AVX2
// functions only) a blend is one instruction, and the AVX builtins are not declared outside them.
template <typename F>
REEFMAP_SLIC_INLINE F Min(const F& a, const F& b) {
#if defined(__x86_64__)
  if constexpr (sizeof(F) == 16) return __builtin_ia32_minps(a, b);
#endif
  return a < b ? a : b;
}
template <typename F>
REEFMAP_SLIC_INLINE F Max(const F& a, const F& b) {
#if defined(__x86_64__)
  if constexpr (sizeof(F) == 16) return __builtin_ia32_maxps(a, b);
#endif
  return a > b ? a : b;
}

template <typename V>
REEFMAP_SLIC_INLINE V Abs(const V& v) {
  return v < V{} ? -v : v;
}

// Σ over the logical lanes of a block's parts by a fixed pairwise tree — lane l with lane l + 4,
// then l + 2, then l + 1 — which is the same for every W (a part of 4 lanes is half a block).
// Short dependency chains matter: the fit reduces dozens of sums per superpixel.
template <typename V, int K>
REEFMAP_SLIC_INLINE auto SumLanes(const V (&parts)[K]) {
  constexpr int W = kSlicLanes / K;
  using Element = std::decay_t<decltype(parts[0][0])>;
  // Integer lanes (counts, coordinates) add in 64 bits, exactly.
  using T = std::conditional_t<std::is_integral_v<Element>, std::int64_t, Element>;
  T half[4];
  if constexpr (W == kSlicLanes) {
    for (int l = 0; l < 4; ++l) half[l] = T(parts[0][l]) + T(parts[0][l + 4]);
  } else {
    static_assert(W == 4, "parts of 4 or 8 lanes");
    for (int l = 0; l < 4; ++l) half[l] = T(parts[0][l]) + T(parts[1][l]);
  }
  return (half[0] + half[2]) + (half[1] + half[3]);
}

}  // namespace reefmap::slic_internal
