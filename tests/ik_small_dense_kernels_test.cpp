// The solver's SIMD-pair kernels (src/ik/null_columns.cpp, projected_jacobian.cpp,
// matrix_vector.cpp) against the plain Eigen expression of the same product, over every size
// class they dispatch on: the fixed k = 1..8 WY update and the column form beyond, odd and even
// row counts (the pair blocks and the scalar tail), 1 to 12 Jacobian rows (1 to 6 pairs, odd rows
// padded) and the fallback beyond, and strided blocks as the solver passes them.
#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "src/ik/small_dense.hpp"

namespace {

using namespace mimic::ik;

Eigen::MatrixXd random_matrix(int rows, int cols, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::MatrixXd m(rows, cols);
    for (int c = 0; c < cols; ++c)
        for (int r = 0; r < rows; ++r) m(r, c) = u(rng);
    return m;
}

// (Z Q)[:, k:] with Q = H_0 ... H_{k-1} from householder_qr of a (rows x m) block: the explicit Q.
TEST(SmallDenseKernels, NullColumnsMatchTheExplicitProductForEveryK) {
    std::mt19937_64 rng(7);
    double worst = 0.0;
    int cases = 0;
    for (int n : {1, 2, 3, 7, 8, 35, 36}) {
        for (int rows = 1; rows <= 24; rows += 1) {
            for (int k = 1; k <= std::min(rows, 11); ++k) {
                Eigen::MatrixXd big = random_matrix(n + 3, rows + 2, rng);  // strided blocks, as in the solver
                const Eigen::MatrixXd big0 = big;
                auto z = big.block(1, 1, n, rows);
                const Eigen::MatrixXd z0 = z;
                Eigen::MatrixXd qr_big = random_matrix(rows + 1, k + 1, rng);
                auto qr = qr_big.topLeftCorner(rows, k);
                Eigen::VectorXd tau(k);
                householder_qr(qr, tau);
                Eigen::MatrixXd q = Eigen::MatrixXd::Identity(rows, rows);
                for (int c = 0; c < rows; ++c) {
                    Eigen::VectorXd col = q.col(c);
                    apply_q(qr, tau, k, col);
                    q.col(c) = col;
                }
                const Eigen::MatrixXd expected = z0 * q;
                Eigen::MatrixXd y(rows, k), t(k, k), w(n, k), wt(n, k);
                null_columns_of_zq(qr, tau, k, z, y, t, w, wt);
                const double gap =
                    rows == k ? 0.0 : (z.rightCols(rows - k) - expected.rightCols(rows - k)).cwiseAbs().maxCoeff();
                worst = std::max(worst, gap);
                EXPECT_EQ(z.leftCols(k), z0.leftCols(k)) << "the range columns are left as they were";
                big.block(1, 1, n, rows) = z0;
                EXPECT_EQ(big, big0) << "wrote outside the block";
                ++cases;
            }
        }
    }
    std::printf("null columns: %d cases, worst gap %.3g\n", cases, worst);
    EXPECT_LT(worst, 1e-13);
}

TEST(SmallDenseKernels, ProjectedJacobianMatchesWJZOverTheMovedVariables) {
    std::mt19937_64 rng(11);
    double worst = 0.0;
    int written = 0, refused = 0;
    for (int m = 1; m <= 14; ++m) {
        for (int n : {6, 35, 36}) {
            for (int r : {1, 2, 5, 24}) {
                if (r > n) continue;  // the free basis has at most n columns
                Eigen::MatrixXd jac_big = random_matrix(m + 2, n, rng);
                auto jac = jac_big.topRows(m);  // outer stride m + 2
                std::vector<int> moved;
                for (int j = 0; j < n; ++j) {
                    if (j % 3 == 1) jac.col(j).setZero();  // a variable this level does not move
                    else moved.push_back(j);
                }
                const Eigen::MatrixXd z = random_matrix(n, r, rng);
                const Eigen::VectorXd sqrtw = random_matrix(m, 1, rng).cwiseAbs();
                const Eigen::MatrixXd expected = (sqrtw.asDiagonal() * jac * z).transpose();
                Eigen::MatrixXd at = Eigen::MatrixXd::Constant(n, m + 1, 7.0);
                Eigen::VectorXd scratch(n * (m + 1));
                const bool ok = projected_jacobian_t(jac, moved.data(), int(moved.size()), z, sqrtw,
                                                     at.topLeftCorner(r, m), scratch);
                if (!ok) {
                    ++refused;
                    EXPECT_GT(m, 12);
                    EXPECT_TRUE((at.array() == 7.0).all()) << "refused: nothing written";
                    continue;
                }
                ++written;
                worst = std::max(worst, (at.topLeftCorner(r, m) - expected).cwiseAbs().maxCoeff());
                EXPECT_TRUE((at.bottomRows(n - r).array() == 7.0).all());
                EXPECT_TRUE((at.col(m).array() == 7.0).all());
            }
        }
    }
    std::printf("projected Jacobian: %d written, %d refused (m > 12), worst gap %.3g\n", written, refused, worst);
    EXPECT_EQ(refused, 2 * (3 + 4 + 4));  // m = 13, 14 on n = 6 (r <= 5), 35 and 36
    EXPECT_LT(worst, 1e-13);
}

TEST(SmallDenseKernels, MatrixVectorMatchesEigenOnStridedBlocks) {
    std::mt19937_64 rng(13);
    double worst = 0.0;
    for (int rows = 0; rows <= 37; ++rows)
        for (int cols : {0, 1, 2, 3, 5, 24, 36}) {
            const Eigen::MatrixXd big = random_matrix(rows + 3, cols + 1, rng);
            const auto a = big.block(1, 1, rows, cols);
            const Eigen::VectorXd x = random_matrix(cols, 1, rng);
            Eigen::VectorXd y = Eigen::VectorXd::Constant(rows + 1, 7.0);
            matrix_vector(a, x, y.head(rows));
            const Eigen::VectorXd expected = a * x;
            if (rows > 0) worst = std::max(worst, (y.head(rows) - expected).cwiseAbs().maxCoeff());
            EXPECT_EQ(y[rows], 7.0) << "wrote past the result";
        }
    std::printf("matrix-vector: worst gap %.3g\n", worst);
    EXPECT_LT(worst, 1e-13);
}

}  // namespace
