/* The closed loops' reference change (reference.h). */
#include "reference.h"
#include "semihost.h"

const nmpc_real reference_start[NMPC_NX] = {0, 0, 0.7, 0, 0, 0, 0, 0};
const nmpc_real reference_target[NMPC_NX] = {1, 0, 0.5, 0, 0, 0, 0, 0};

void reference_print(void)
{
    nmpc_real words[4 + 3 * NMPC_NX + NMPC_NU];
    int i;
    words[0] = (nmpc_real)NMPC_DU_MAX;
    words[1] = (nmpc_real)NMPC_UT_MAX;
    words[2] = (nmpc_real)NMPC_PHI_MAX;
    words[3] = (nmpc_real)REFERENCE_CHANGE;
    for (i = 0; i < NMPC_NX; ++i) {
        words[4 + i] = reference_start[i];
        words[4 + NMPC_NX + i] = reference_target[i];
        words[4 + 2 * NMPC_NX + i] = nmpc_weight_Q[i];
    }
    for (i = 0; i < NMPC_NU; ++i) words[4 + 3 * NMPC_NX + i] = nmpc_weight_R[i];
    semihost_write_words("scenario", words, (int)sizeof words);
}
