#pragma once
// Two doubles as one SIMD value for the solver's small kernels (GCC / Clang vector extension:
// SSE2 on x86-64, NEON on ARM). Written out because at these sizes GCC's own vectorizer pairs
// the wrong index (the accumulators instead of the rows) and spills (seen in perf annotate).
namespace mimic::ik::simd {

using Pair = double __attribute__((vector_size(16)));

inline Pair load_pair(const double* p) {
    Pair v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}
inline void store_pair(double* p, Pair v) { __builtin_memcpy(p, &v, sizeof v); }
inline Pair broadcast(double x) { return Pair{x, x}; }

// Sum of a[i] b[i] over n entries, as two SIMD pairs of partial sums (then the odd last entry):
// the reflectors' dot products are 2 to 36 long, where Eigen's segment dot spends most of its
// time on set-up and alignment peeling.
inline double dot_raw(const double* a, const double* b, long n) {
    Pair s0 = {0.0, 0.0}, s1 = {0.0, 0.0};
    long i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += load_pair(a + i) * load_pair(b + i);
        s1 += load_pair(a + i + 2) * load_pair(b + i + 2);
    }
    if (i + 2 <= n) s0 += load_pair(a + i) * load_pair(b + i), i += 2;
    s0 += s1;
    double s = s0[0] + s0[1];
    if (i < n) s += a[i] * b[i];
    return s;
}

// y[i] -= w v[i] over n entries.
inline void axpy_raw(double w, const double* v, double* y, long n) {
    const Pair wp = broadcast(w);
    long i = 0;
    for (; i + 2 <= n; i += 2) store_pair(y + i, load_pair(y + i) - wp * load_pair(v + i));
    if (i < n) y[i] -= w * v[i];
}

}  // namespace mimic::ik::simd
