#pragma once
// Min-plus (tropical) kernels: the inner loop of Floyd–Warshall and of the
// exact task planner. One implementation per ISA, each in its own translation
// unit compiled with its own flags; the best one the CPU supports is chosen at
// run time. Never requires -march=native.
#include <atomic>
#include <cstddef>
#include <string>

#include "taws/kernels/StopCheck.h"

namespace taws::kernels {

enum class Isa { scalar, avx2, avx512 };

// The best ISA this CPU supports (cached), or the one forced by the
// environment variable TAWS_ISA=scalar|avx2|avx512 when the CPU has it.
Isa best_isa();
const char* to_string(Isa isa);
// True when the CPU (and OS) support `isa`.
bool isa_supported(Isa isa);

// C[i][j] = min(C[i][j], min_k A[i][k] + B[k][j]) for i < m, j < n, k < depth.
// Row-major with leading dimensions lda, ldb, ldc (in floats). C must not alias A or B.
void minplus_update(float* C, std::size_t ldc, const float* A, std::size_t lda, const float* B, std::size_t ldb,
                    std::size_t m, std::size_t n, std::size_t depth, Isa isa);
inline void minplus_update(float* C, std::size_t ldc, const float* A, std::size_t lda, const float* B, std::size_t ldb,
                           std::size_t m, std::size_t n, std::size_t depth) {
  minplus_update(C, ldc, A, lda, B, ldb, m, n, depth, best_isa());
}

// y[j] = min(y[j], min_i x[i] + M[i][j]) for i < rows, j < cols (vector-matrix).
void minplus_vector(float* y, const float* x, const float* M, std::size_t ldm, std::size_t rows, std::size_t cols,
                    Isa isa);
inline void minplus_vector(float* y, const float* x, const float* M, std::size_t ldm, std::size_t rows,
                           std::size_t cols) {
  minplus_vector(y, x, M, ldm, rows, cols, best_isa());
}

// In-place all-pairs shortest paths on a dense n x n cost matrix (row-major,
// leading dimension ld >= n; +inf for no edge, 0 on the diagonal). Blocked
// Floyd–Warshall, parallel over blocks (TBB).
void floyd_warshall(float* D, std::size_t n, std::size_t ld, Isa isa);
inline void floyd_warshall(float* D, std::size_t n, std::size_t ld) {
  floyd_warshall(D, n, ld, best_isa());
}
// The same, stopping soon after `stop` says so (asked between block steps and
// tasks; a run of minutes stops within a fraction of a second). Returns false
// when it stopped early, D then being partly updated.
bool floyd_warshall(float* D, std::size_t n, std::size_t ld, Isa isa, StopCheck stop);

}  // namespace taws::kernels
