// CMC's static optimization (min sum w x^2, A x = b, bounds) through Ipopt,
// against closed forms (Lagrange: x = W^-1 A^T (A W^-1 A^T)^-1 b when no bound is
// active) and a brute-force search along the constraint when one is.
#include "kneesim/StaticOptimizer.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace kneesim;

TEST(StaticOptimizer, MatchesTheLagrangeSolutionWithOneConstraint) {
    // Three "muscles" with capacities a_i toward one desired acceleration b.
    StaticOptimizationProblem p;
    p.n = 3; p.m = 1;
    p.weight = {1.0, 2.0, 0.5};
    p.lower = {0, 0, 0}; p.upper = {1, 1, 1};
    p.A = {0.8, 1.5, 0.4};
    p.b = {0.9};
    StaticOptimizer opt;
    StaticOptimizationResult r = opt.solve(p);
    ASSERT_TRUE(r.success) << r.status;
    double s = 0;
    for (int i = 0; i < 3; ++i) s += p.A[i] * p.A[i] / p.weight[i];
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.x[i], p.A[i] / p.weight[i] * p.b[0] / s, 1e-7) << i;
    EXPECT_LT(r.constraintViolation, 1e-9);
}

TEST(StaticOptimizer, MatchesTheLagrangeSolutionWithTwoConstraints) {
    StaticOptimizationProblem p;
    p.n = 3; p.m = 2;
    p.weight = {1.0, 1.0, 3.0};
    p.lower = {-1, -1, -1}; p.upper = {1, 1, 1};
    p.A = {1.0, 0.5, 0.2,
           -0.3, 1.0, 0.6};
    p.b = {0.4, 0.2};
    StaticOptimizer opt;
    StaticOptimizationResult r = opt.solve(p);
    ASSERT_TRUE(r.success) << r.status;
    // S = A W^-1 A^T (2x2), lambda = S^-1 b, x = W^-1 A^T lambda.
    double S[2][2] = {{0, 0}, {0, 0}};
    for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k)
            for (int i = 0; i < 3; ++i) S[j][k] += p.A[j * 3 + i] * p.A[k * 3 + i] / p.weight[i];
    const double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
    const double l0 = (S[1][1] * p.b[0] - S[0][1] * p.b[1]) / det, l1 = (-S[1][0] * p.b[0] + S[0][0] * p.b[1]) / det;
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(r.x[i], (p.A[i] * l0 + p.A[3 + i] * l1) / p.weight[i], 1e-7) << i;
}

TEST(StaticOptimizer, MatchesBruteForceWhenABoundIsActive) {
    // The cheap muscle alone would need x1 > 1: it saturates and the other makes up.
    StaticOptimizationProblem p;
    p.n = 2; p.m = 1;
    p.weight = {0.1, 1.0};
    p.lower = {0, 0}; p.upper = {1, 1};
    p.A = {1.0, 0.5};
    p.b = {1.3};
    StaticOptimizer opt;
    StaticOptimizationResult r = opt.solve(p);
    ASSERT_TRUE(r.success) << r.status;
    double best = 1e300, bx = 0;
    for (int k = 0; k <= 200000; ++k) {
        const double x1 = k / 200000.0, x2 = (p.b[0] - x1) / 0.5;
        if (x2 < 0 || x2 > 1) continue;
        const double c = p.weight[0] * x1 * x1 + p.weight[1] * x2 * x2;
        if (c < best) { best = c; bx = x1; }
    }
    EXPECT_NEAR(r.x[0], bx, 1e-5);
    EXPECT_NEAR(r.x[0], 1.0, 1e-6);  // saturated
    EXPECT_NEAR(r.x[1], 0.6, 1e-5);
    EXPECT_NEAR(r.cost, best, 1e-6);
}

TEST(StaticOptimizer, ReportsInfeasibleDemands) {
    StaticOptimizationProblem p;
    p.n = 2; p.m = 1;
    p.weight = {1, 1};
    p.lower = {0, 0}; p.upper = {1, 1};
    p.A = {1.0, 1.0};
    p.b = {3.0};  // needs more than both at full activation
    StaticOptimizer opt;
    StaticOptimizationResult r = opt.solve(p);
    EXPECT_FALSE(r.success);
    EXPECT_FALSE(r.status.empty());
    EXPECT_THROW(opt.solve(StaticOptimizationProblem{}), std::invalid_argument);
}
