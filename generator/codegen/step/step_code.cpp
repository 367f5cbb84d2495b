#include "codegen/step/step_code.h"

namespace irkgen::codegen {

MemoryMember sensitivity_member(const EmitContext& ctx) {
  return {"real", "sens", ctx.nx() * ctx.nw(),
          ctx.loops_over_directions()
              ? "dx_n/dw, row-major: sens[r*NW + w]"
              : "dx_n/dw, row-major: sens[r*NW + w]; only the entries of its structural pattern are kept (the others "
                "are those of [I 0 0], and dx_end gets them)"};
}

}  // namespace irkgen::codegen
