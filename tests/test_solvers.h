#pragma once
// The solver back ends this build of lapdeform has, for tests that run on each of them.

#include <lapdeform/solver.h>

#include <vector>

namespace lapdeform {

/// Every concrete back end this build has (not `Auto`, which resolves to one of them, with
/// CHOLMOD sometimes solving on a simplicial copy: solver_test.cpp tests that path).
inline std::vector<SolverKind> available_solvers()
{
    std::vector<SolverKind> kinds;
    for (SolverKind k : {SolverKind::Cholesky, SolverKind::LU, SolverKind::Cholmod,
                         SolverKind::CholmodSimplicial})
        if (solver_available(k))
            kinds.push_back(k);
    return kinds;
}

}  // namespace lapdeform
