// The portable reference: straightforward loops, included by the scalar unit
// (the SIMD units must match it bit for bit). No include guard: it is meant to
// be included inside an ISA namespace.
// The includer provides <algorithm> and <cstddef>.

void minplus_update(float* C, std::size_t ldc, const float* A, std::size_t lda, const float* B, std::size_t ldb,
                    std::size_t m, std::size_t n, std::size_t depth) {
  for (std::size_t i = 0; i < m; ++i) {
    float* c = C + i * ldc;
    for (std::size_t k = 0; k < depth; ++k) {
      const float a = A[i * lda + k];
      const float* b = B + k * ldb;
      for (std::size_t j = 0; j < n; ++j) c[j] = std::min(c[j], a + b[j]);
    }
  }
}

void minplus_vector(float* y, const float* x, const float* M, std::size_t ldm, std::size_t rows, std::size_t cols) {
  for (std::size_t i = 0; i < rows; ++i) {
    const float a = x[i];
    const float* m = M + i * ldm;
    for (std::size_t j = 0; j < cols; ++j) y[j] = std::min(y[j], a + m[j]);
  }
}

void block_closure(float* D, std::size_t ld, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    const float* dk = D + k * ld;
    for (std::size_t i = 0; i < n; ++i) {
      const float a = D[i * ld + k];  // read before row i changes (row k itself when i == k)
      float* di = D + i * ld;
      for (std::size_t j = 0; j < n; ++j) di[j] = std::min(di[j], a + dk[j]);
    }
  }
}
