/* The reference change of the crane's closed loops (this example's and
   examples/mhe_crane's): at rest with the load 0.7 below the trolley, the
   initial reference; at sample REFERENCE_CHANGE, 1 to the right and 0.2 up. */
#ifndef REFERENCE_H
#define REFERENCE_H

#include "nmpc.h"

#define REFERENCE_CHANGE 5 /* samples at the initial reference */

extern const nmpc_real reference_start[NMPC_NX];
extern const nmpc_real reference_target[NMPC_NX];

/* Writes the line "scenario" the checker reads (closed_loop.py): the bounds
   the plant must keep (|du|, |uT|, |phi|), the sample of the reference
   change, the initial state and reference, the target reference, and the
   weights Q and R of the cost it reports. */
void reference_print(void);

#endif
