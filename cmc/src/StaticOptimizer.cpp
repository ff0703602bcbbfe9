#include "kneesim/StaticOptimizer.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kneesim {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class QuadraticProgram : public Ipopt::TNLP {
public:
    const StaticOptimizationProblem* p = nullptr;
    std::vector<double> start, solution;
    double cost = 0;

    bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
        n = p->n;
        m = p->m;
        nnz_jac = p->n * p->m;  // dense A
        nnz_h = p->n;           // diagonal Hessian
        style = C_STYLE;
        return true;
    }
    bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
        for (Index i = 0; i < n; ++i) { xl[i] = p->lower[i]; xu[i] = p->upper[i]; }
        for (Index j = 0; j < m; ++j) gl[j] = gu[j] = p->b[j];
        return true;
    }
    bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
        if (init_x)
            for (Index i = 0; i < n; ++i) x[i] = start[i];
        return true;
    }
    bool eval_f(Index n, const Number* x, bool, Number& f) override {
        f = 0;
        for (Index i = 0; i < n; ++i) f += p->weight[i] * x[i] * x[i];
        return true;
    }
    bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
        for (Index i = 0; i < n; ++i) g[i] = 2 * p->weight[i] * x[i];
        return true;
    }
    bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
        for (Index j = 0; j < m; ++j) {
            double s = 0;
            for (Index i = 0; i < n; ++i) s += p->A[size_t(j) * n + i] * x[i];
            g[j] = s;
        }
        return true;
    }
    bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* iRow, Index* jCol, Number* values) override {
        if (!values) {
            for (Index j = 0, k = 0; j < m; ++j)
                for (Index i = 0; i < n; ++i, ++k) { iRow[k] = j; jCol[k] = i; }
        } else {
            std::copy(p->A.begin(), p->A.end(), values);
        }
        return true;
    }
    bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index, Index* iRow,
                Index* jCol, Number* values) override {
        if (!values) {
            for (Index i = 0; i < n; ++i) iRow[i] = jCol[i] = i;
        } else {
            for (Index i = 0; i < n; ++i) values[i] = obj_factor * 2 * p->weight[i];  // constraints are linear
        }
        return true;
    }
    void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                           const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                           Ipopt::IpoptCalculatedQuantities*) override {
        solution.assign(x, x + n);
        cost = obj;
    }
};

const char* statusText(Ipopt::ApplicationReturnStatus s) {
    switch (s) {
        case Ipopt::Solve_Succeeded: return "solved";
        case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
        case Ipopt::Infeasible_Problem_Detected: return "infeasible: no controls reach the desired accelerations within the bounds";
        case Ipopt::Maximum_Iterations_Exceeded: return "maximum iterations exceeded";
        case Ipopt::Restoration_Failed: return "restoration failed (likely infeasible)";
        default: return "failed";
    }
}

}  // namespace

struct StaticOptimizer::Impl {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
    Ipopt::SmartPtr<QuadraticProgram> qp = new QuadraticProgram;
    std::vector<double> previous;
};

StaticOptimizer::StaticOptimizer() : impl_(std::make_unique<Impl>()) {
    impl_->app = IpoptApplicationFactory();
    auto o = impl_->app->Options();
    o->SetIntegerValue("print_level", 0);
    o->SetStringValue("sb", "yes");  // no banner
    o->SetNumericValue("tol", 1e-10);
    o->SetIntegerValue("max_iter", 500);
    o->SetStringValue("hessian_constant", "yes");
    o->SetStringValue("jac_c_constant", "yes");
    o->SetStringValue("mu_strategy", "adaptive");
    if (impl_->app->Initialize() != Ipopt::Solve_Succeeded)
        throw std::runtime_error("StaticOptimizer: Ipopt failed to initialise");
}

StaticOptimizer::~StaticOptimizer() = default;

StaticOptimizationResult StaticOptimizer::solve(const StaticOptimizationProblem& p, const std::vector<double>* warm) {
    if (p.n <= 0 || int(p.weight.size()) != p.n || int(p.lower.size()) != p.n || int(p.upper.size()) != p.n ||
        int(p.b.size()) != p.m || int(p.A.size()) != p.n * p.m)
        throw std::invalid_argument("StaticOptimizer: problem sizes are inconsistent");
    QuadraticProgram& qp = *impl_->qp;
    qp.p = &p;
    if (warm && int(warm->size()) == p.n) qp.start = *warm;
    else if (int(impl_->previous.size()) == p.n) qp.start = impl_->previous;
    else {
        qp.start.resize(p.n);
        for (int i = 0; i < p.n; ++i) qp.start[i] = 0.5 * (p.lower[i] + p.upper[i]);
    }
    for (int i = 0; i < p.n; ++i) qp.start[i] = std::clamp(qp.start[i], p.lower[i], p.upper[i]);
    Ipopt::ApplicationReturnStatus st = impl_->app->OptimizeTNLP(impl_->qp);
    StaticOptimizationResult r;
    r.status = statusText(st);
    r.success = st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
    r.x = qp.solution;
    r.cost = qp.cost;
    if (Ipopt::IsValid(impl_->app->Statistics())) r.iterations = impl_->app->Statistics()->IterationCount();
    for (int j = 0; j < p.m && int(r.x.size()) == p.n; ++j) {
        double s = -p.b[j];
        for (int i = 0; i < p.n; ++i) s += p.A[size_t(j) * p.n + i] * r.x[i];
        r.constraintViolation = std::max(r.constraintViolation, std::abs(s));
    }
    if (r.success) impl_->previous = r.x;
    return r;
}

}  // namespace kneesim
