// The SUNDIALS callbacks of an OdeProblem (reference.h), shared by the
// CVODES reference and the ARKODE peer: f and the dense df/dx.
#pragma once

#include <vector>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "reference.h"

namespace irkgen_test {

struct OdeUserData {
  const OdeProblem* problem;
  const double* u;
  const double* p;
  std::vector<double> jac;  // scratch, nx x nw
};

inline int ode_rhs(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* d = static_cast<OdeUserData*>(data);
  d->problem->rhs(t, N_VGetArrayPointer(y), d->u, d->p, N_VGetArrayPointer(ydot));
  return 0;
}

inline int ode_jacobian(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  auto* d = static_cast<OdeUserData*>(data);
  const int nx = d->problem->nx, nw = d->problem->nw();
  d->problem->jacobian(t, N_VGetArrayPointer(y), d->u, d->p, d->jac.data());
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < nx; ++j) SM_ELEMENT_D(J, i, j) = d->jac[static_cast<std::size_t>(i * nw + j)];
  return 0;
}

}  // namespace irkgen_test
