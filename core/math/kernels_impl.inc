// The kernels of kernels.h, written once with GCC/Clang vector extensions and compiled per instruction set.
//
// Included by kernels_generic.cpp, kernels_avx2.cpp and kernels_avx512.cpp inside a namespace of their own, after
// defining BLENDMAP_SIMD_WIDTH (floats in the widest vector) and BLENDMAP_SIMD_NAME. No headers and no std:: calls
// in here: every function must be this instruction set's own copy (an inline std::min instantiated with AVX-512
// enabled must not end up called from the portable path).
//
// Exactness: each function computes per label what the scalar reference computes, with the same operations in the
// same order. `a < b ? a : b` style selects reproduce std::min / std::max. Tails (pairCosts' triangular rows, flat
// arrays): n >= W values are covered by chunks at 0, W, 2W, ... and one last chunk at n - W that may overlap the
// previous one; those kernels are idempotent per element (they recompute and rewrite the same value, and reduce by
// min / max), so the overlap changes nothing. Rows shorter than 4 use the same code with W = 1 (plain floats). The
// message kernel works on the circulant layout, whose rows are whole vectors.

// Vector types of W lanes (GCC ignores a vector_size that depends on a template parameter, hence one per width), the
// lane indices 0..W-1, and the two halves of a vector (for horizontal reductions by halving).
template <int W>
struct VecTypes;
template <>
struct VecTypes<2> {
  typedef float F __attribute__((vector_size(8)));
  typedef int I __attribute__((vector_size(8)));
  static constexpr F fiota = {0, 1};
  static constexpr I iiota = {0, 1};
  static inline float lo(F v) { return v[0]; }
  static inline float hi(F v) { return v[1]; }
};
template <>
struct VecTypes<4> {
  typedef float F __attribute__((vector_size(16)));
  typedef int I __attribute__((vector_size(16)));
  static constexpr F fiota = {0, 1, 2, 3};
  static constexpr I iiota = {0, 1, 2, 3};
  static inline VecTypes<2>::F lo(F v) { return __builtin_shufflevector(v, v, 0, 1); }
  static inline VecTypes<2>::F hi(F v) { return __builtin_shufflevector(v, v, 2, 3); }
};
#if BLENDMAP_SIMD_WIDTH >= 8
template <>
struct VecTypes<8> {
  typedef float F __attribute__((vector_size(32)));
  typedef int I __attribute__((vector_size(32)));
  static constexpr F fiota = {0, 1, 2, 3, 4, 5, 6, 7};
  static constexpr I iiota = {0, 1, 2, 3, 4, 5, 6, 7};
  static inline VecTypes<4>::F lo(F v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3); }
  static inline VecTypes<4>::F hi(F v) { return __builtin_shufflevector(v, v, 4, 5, 6, 7); }
};
#endif
#if BLENDMAP_SIMD_WIDTH >= 16
template <>
struct VecTypes<16> {
  typedef float F __attribute__((vector_size(64)));
  typedef int I __attribute__((vector_size(64)));
  static constexpr F fiota = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  static constexpr I iiota = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  static inline VecTypes<8>::F lo(F v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7); }
  static inline VecTypes<8>::F hi(F v) { return __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15); }
};
#endif

template <int W>
struct Lanes {
  typedef typename VecTypes<W>::F F;
  typedef typename VecTypes<W>::I I;
  static inline F load(const float* p) {
    F v;
    __builtin_memcpy(&v, p, sizeof(F));
    return v;
  }
  static inline void store(float* p, F v) { __builtin_memcpy(p, &v, sizeof(F)); }
  static inline F splat(float x) { return x - F{}; }  // x - (+0) is x exactly (also for -0): a plain broadcast
  static inline F iota(float start) { return splat(start) + VecTypes<W>::fiota; }
  static inline I iotaInt(int start) { return start + VecTypes<W>::iiota; }
  static inline float hmin(F v) {
    const auto lo = VecTypes<W>::lo(v), hi = VecTypes<W>::hi(v);
    return Lanes<W / 2>::hmin(hi < lo ? hi : lo);
  }
  static inline float hmax(F v) {
    const auto lo = VecTypes<W>::lo(v), hi = VecTypes<W>::hi(v);
    return Lanes<W / 2>::hmax(lo < hi ? hi : lo);
  }
};

template <>
struct Lanes<1> {
  typedef float F;
  typedef int I;
  static inline F load(const float* p) { return *p; }
  static inline void store(float* p, F v) { *p = v; }
  static inline F splat(float x) { return x; }
  static inline F iota(float start) { return start; }
  static inline I iotaInt(int start) { return start; }
  static inline float hmin(F v) { return v; }
  static inline float hmax(F v) { return v; }
};

constexpr int kMaxWidth = BLENDMAP_SIMD_WIDTH;
constexpr float kInf = __builtin_inff();
constexpr float kFloatMax = __FLT_MAX__;

// Calls f.template operator()<W>() with the widest W <= n among kMaxWidth, kMaxWidth / 2, ..., 4, else W = 1.
template <int W = kMaxWidth, class Fn>
inline auto withWidth(int n, Fn&& f) {
  if constexpr (W < 4) {
    return f.template operator()<1>();
  } else {
    if (n >= W) return f.template operator()<W>();
    return withWidth<W / 2>(n, f);
  }
}

// Chunk offsets covering [0, n) with width W (the last one may overlap); W = 1 visits every element.
template <int W, class Fn>
inline void forChunks(int n, Fn&& chunk) {
  int k = 0;
  for (; k + W <= n; k += W) chunk(k);
  if (k < n) chunk(n - W);
}

// ---------------------------------------------------------------------------------------------------------------
// Unary costs: the pair QP of pose_pair_qp.h, every candidate evaluated and the answer selected per lane.

template <int W>
inline typename Lanes<W>::F pairCost(typename Lanes<W>::F gaa, typename Lanes<W>::F gab, typename Lanes<W>::F gbb,
                                     typename Lanes<W>::F ba, typename Lanes<W>::F bb, typename Lanes<W>::F c,
                                     bool simplex) {
  using L = Lanes<W>;
  using F = typename L::F;
  const F zero = L::splat(0.0f), one = L::splat(1.0f), two = L::splat(2.0f);
  auto obj = [&](F wa, F wb) {
    return c - two * (wa * ba + wb * bb) + wa * wa * gaa + two * wa * wb * gab + wb * wb * gbb;
  };
  auto max0 = [&](F x) { return zero < x ? x : zero; };  // std::max(T(0), x)
  auto clamp01 = [&](F x) {                                // std::min(T(1), std::max(T(0), x))
    const F y = zero < x ? x : zero;
    return y < one ? y : one;
  };
  // kappa of fitPosePair: std::max(1e-12, 64 * FLT_EPSILON) = 2^-17.
  const float e12 = static_cast<float>(1e-12);  // T(1e-12) there
  const F kappa = L::splat(64.0f * __FLT_EPSILON__ > e12 ? 64.0f * __FLT_EPSILON__ : e12);
  const F tiny = L::splat(e12) * (gaa + gbb);
  const F det = gaa * gbb - gab * gab;
  const F wa = (gbb * ba - gab * bb) / det;
  const F wb = (gaa * bb - gab * ba) / det;
  const auto inside = simplex ? ((wa >= zero) & (wb >= zero) & (wa + wb <= one))
                              : ((wa >= zero) & (wb >= zero) & (wa <= one) & (wb <= one));
  const auto interior = (det > kappa * gaa * gbb) & inside;
  const F fInterior = max0(obj(wa, wb));
  F best = L::splat(kFloatMax);
  auto consider = [&](F f) { best = f < best ? f : best; };
  consider(obj(gaa > tiny ? clamp01(ba / gaa) : zero, zero));
  consider(obj(zero, gbb > tiny ? clamp01(bb / gbb) : zero));
  if (simplex) {
    const F q = gaa - two * gab + gbb;
    const F s = clamp01((ba - bb + gbb - gab) / q);
    const F f3 = obj(s, one - s);
    const F withEdge = f3 < best ? f3 : best;
    const F f10 = obj(one, zero), f01 = obj(zero, one);
    F withEnds = f10 < best ? f10 : best;
    withEnds = f01 < withEnds ? f01 : withEnds;
    best = q > tiny ? withEdge : withEnds;
  } else {
    consider(obj(one, gbb > tiny ? clamp01((bb - gab) / gbb) : zero));
    consider(obj(gaa > tiny ? clamp01((ba - gab) / gaa) : zero, one));
  }
  best = max0(best);
  return interior ? fInterior : best;
}

void pairCostsImpl(const float* gram, const float* diag, const float* b, float c, float scale, int numPoses,
                   bool simplex, float* out) {
  const int P = numPoses;
  int l = 0;
  for (int a = 0; a + 1 < P; ++a) {
    const int n = P - 1 - a;
    const float gaa = gram[a * P + a], ba = b[a];
    const float* gcol = gram + a * P + a + 1;  // G(q, a) = G(a, q), q = a + 1 ..
    const float* d = diag + a + 1;
    const float* bq = b + a + 1;
    float* o = out + l;
    withWidth(n, [&]<int W>() {
      using L = Lanes<W>;
      const auto vgaa = L::splat(gaa), vba = L::splat(ba), vc = L::splat(c), vs = L::splat(scale);
      forChunks<W>(n, [&](int k) {
        L::store(o + k, vs * pairCost<W>(vgaa, L::load(gcol + k), L::load(d + k), vba, L::load(bq + k), vc, simplex));
      });
    });
    l += n;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// BP.

void sumBeliefsImpl(const float* theta, const float* const* incoming, int count, int n, float* out) {
  withWidth(n, [&]<int W>() {
    using L = Lanes<W>;
    forChunks<W>(n, [&](int k) {
      auto acc = L::load(theta + k);
      for (int e = 0; e < count; ++e) acc = acc + L::load(incoming[e] + k);
      L::store(out + k, acc);
    });
  });
}

// The circulant layout (kernels.h): row r holds labels {a, (a + r + 1) mod P} at lane a. The row width is a multiple
// of 16, so every row is whole chunks of any W <= 16 and nothing below has a tail.

// One message; WR > 0 is the row width known at compile time (everything unrolls and the accumulators stay in
// registers), WR == 0 reads it from the shape.
template <int WR>
inline float sendMessageRows(const CirculantShape& shape, const float* belief, const float* incoming, float ks,
                             float* message, float* scratch) {
  constexpr int W = kMaxWidth;
  using L = Lanes<W>;
  using F = typename L::F;
  using I = typename L::I;
  const int P = shape.poses, R = shape.rows;
  const int Wr = WR > 0 ? WR : shape.width;
  constexpr int kStack = WR > 0 ? WR / W : 1;
  F stack1[kStack], stack2[kStack];
  float* h = scratch;  // R rows of 2 Wr: h at lanes 0 .. P-1 and again from lane P on (for rotated reads)
  float* A = scratch + 2 * R * Wr;  // 2 Wr: A[p] = min of h over labels holding p, and again from P on
  float* spill = A + 2 * Wr;        // 2 Wr: the accumulators when the width is not known at compile time
  // acc1: min over rows of h at lane a (each label's pose a); acc2: the same read rotated (each label's other pose).
  auto get = [&](int which, int c) {
    if constexpr (WR > 0) return which == 1 ? stack1[c] : stack2[c];
    return L::load(spill + (which - 1) * Wr + c * W);
  };
  auto set = [&](int which, int c, F v) {
    if constexpr (WR > 0) {
      (which == 1 ? stack1 : stack2)[c] = v;
    } else {
      L::store(spill + (which - 1) * Wr + c * W, v);
    }
  };
  const int C = Wr / W;
  const auto inf = L::splat(kInf);
  for (int c = 0; c < C; ++c) set(1, c, inf), set(2, c, inf);
  // Pass 1a: h = belief - incoming, row by row, stored twice (chunks in reverse order, so the second copy, from lane P
  // on, is written after the first copy's padding lanes it overlaps); lane-wise minima give every label's pose a.
  for (int r = 0; r < R; ++r) {
    const float* bl = belief + r * Wr;
    const float* in = incoming + r * Wr;
    float* hr = h + 2 * r * Wr;
    for (int c = C - 1; c >= 0; --c) {
      const auto v = L::load(bl + c * W) - L::load(in + c * W);
      L::store(hr + c * W, v);
      L::store(hr + P + c * W, v);
      const auto m = get(1, c);
      set(1, c, v < m ? v : m);
    }
  }
  // Pass 1b: lane a's other pose is p = (a + r + 1) mod P, so pose p reads lane (p - r - 1) mod P: a rotated load.
  for (int r = 0; r < R; ++r) {
    const float* hr = h + 2 * r * Wr + (P - r - 1);
    for (int c = 0; c < C; ++c) {
      const auto v = L::load(hr + c * W);
      const auto m = get(2, c);
      set(2, c, v < m ? v : m);
    }
  }
  // A = the lane-wise min of both (padding lanes +inf), stored twice like h; its minimum is min h.
  auto vmin = inf;
  for (int c = C - 1; c >= 0; --c) {
    const auto a1 = get(1, c), a2 = get(2, c);
    auto a = a2 < a1 ? a2 : a1;
    a = L::iotaInt(c * W) < P ? a : inf;
    L::store(A + c * W, a);
    L::store(A + P + c * W, a);
    vmin = a < vmin ? a : vmin;
  }
  const float hmin = L::hmin(vmin);
  // Pass 2: m = min(h, k_s + min(A[a], A[b]), 2 k_s + min h) - min m, where min m = min h (every term is >= min h
  // and the argmin of h attains it), written over the old message. The change |new - old| is taken on real labels
  // only: one AND with `valid` (0x7fffffff there, 0 on padding) is both the fabs and the mask.
  const float far = 2.0f * ks + hmin;
  const auto vks = L::splat(ks), vfar = L::splat(far), vh = L::splat(hmin);
  I worst = I{};
  for (int r = 0; r < R; ++r) {
    const float* hr = h + 2 * r * Wr;
    const float* Ab = A + r + 1;
    const int* valid = shape.valid + r * Wr;
    float* out = message + r * Wr;
    for (int c = 0; c < C; ++c) {
      const auto aa = L::load(A + c * W), ab = L::load(Ab + c * W);
      const auto near = vks + (ab < aa ? ab : aa);
      const auto hv = L::load(hr + c * W);
      auto v = near < hv ? near : hv;
      v = vfar < v ? vfar : v;
      v = v - vh;
      I ok;
      __builtin_memcpy(&ok, valid + c * W, sizeof ok);
      const auto d = v - L::load(out + c * W);
      I bits;
      __builtin_memcpy(&bits, &d, sizeof bits);
      bits &= ok;                                          // |d| as bits on real labels, +0 on padding
      worst = worst < bits ? bits : worst;                 // non-negative floats order like their bits
      L::store(out + c * W, v);
    }
  }
  F w;
  __builtin_memcpy(&w, &worst, sizeof w);
  return L::hmax(w);
}

float sendMessageImpl(const CirculantShape& shape, const float* belief, const float* incoming, float ks,
                      float* message, float* scratch) {
  switch (shape.width) {
    case 16: return sendMessageRows<16>(shape, belief, incoming, ks, message, scratch);
    case 32: return sendMessageRows<32>(shape, belief, incoming, ks, message, scratch);
    case 48: return sendMessageRows<48>(shape, belief, incoming, ks, message, scratch);
    case 64: return sendMessageRows<64>(shape, belief, incoming, ks, message, scratch);
    default: return sendMessageRows<0>(shape, belief, incoming, ks, message, scratch);
  }
}

void addTemporalImpl(const float* lanePoseA, const float* lanePoseB, int n, int pa, int pb, float kt,
                     float* theta) {
  withWidth(n, [&]<int W>() {
    using L = Lanes<W>;
    const auto one = L::splat(1.0f), zero = L::splat(0.0f), two = L::splat(2.0f), vk = L::splat(kt);
    const auto vpa = L::splat(static_cast<float>(pa)), vpb = L::splat(static_cast<float>(pb));
    forChunks<W>(n, [&](int k) {
      const auto a = L::load(lanePoseA + k), b = L::load(lanePoseB + k);
      const auto shared = (a == vpa ? one : zero) + (a == vpb ? one : zero) + (b == vpa ? one : zero) +
                          (b == vpb ? one : zero);
      L::store(theta + k, L::load(theta + k) + vk * (two - shared));
    });
  });
}

int argminLabelImpl(const float* v, const int* labelOfLane, int n) {
  constexpr int kNone = 0x7fffffff;
  if (n <= 0) return -1;
  return withWidth(n, [&]<int W>() -> int {
    using L = Lanes<W>;
    if constexpr (W == 1) {
      float m = kInf;
      int label = kNone;
      for (int k = 0; k < n; ++k)
        if (v[k] < m || (v[k] == m && labelOfLane[k] < label)) m = v[k], label = labelOfLane[k];
      return label;
    } else {
      using I = typename L::I;
      auto best = L::splat(kInf);
      forChunks<W>(n, [&](int k) {
        const auto x = L::load(v + k);
        best = x < best ? x : best;
      });
      const auto m = L::splat(L::hmin(best));
      I acc = kNone - I{};
      forChunks<W>(n, [&](int k) {
        I lab;
        __builtin_memcpy(&lab, labelOfLane + k, sizeof lab);
        const I cand = L::load(v + k) == m ? lab : acc;
        acc = cand < acc ? cand : acc;
      });
      int label = kNone;
      for (int j = 0; j < W; ++j) label = acc[j] < label ? acc[j] : label;
      return label;
    }
  });
}

const Kernels kTable = {BLENDMAP_SIMD_NAME, &pairCostsImpl,   &sumBeliefsImpl,
                        &sendMessageImpl,   &addTemporalImpl, &argminLabelImpl};
