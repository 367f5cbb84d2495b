#include "integrator_catalog.h"

#include <stdexcept>

#define IRKGEN_INTEGRATOR(name) extern const irkgen_test::GeneratedIntegrator name##_info;
#include "catalog_list.inc"
#undef IRKGEN_INTEGRATOR

namespace irkgen_test {

OdeProblem GeneratedIntegrator::problem() const {
  OdeProblem p;
  p.nx = nx;
  p.nu = nu;
  p.np = np;
  p.rhs = rhs;
  p.jacobian = rhs_jacobian;
  return p;
}

DaeProblem GeneratedIntegrator::dae_problem() const {
  DaeProblem p;
  p.nx = nx;
  p.nz = nz;
  p.nu = nu;
  p.np = np;
  p.residual = residual;
  p.jacobian = residual_jacobian;
  return p;
}

const std::vector<const GeneratedIntegrator*>& all_integrators() {
  static const std::vector<const GeneratedIntegrator*> all = {
#define IRKGEN_INTEGRATOR(name) &name##_info,
#include "catalog_list.inc"
#undef IRKGEN_INTEGRATOR
  };
  return all;
}

const GeneratedIntegrator& integrator(const std::string& name) {
  for (const GeneratedIntegrator* g : all_integrators())
    if (name == g->name) return *g;
  throw std::out_of_range("no generated integrator named '" + name + "' in this test build");
}

}  // namespace irkgen_test
