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

}  // namespace mimic::ik::simd
