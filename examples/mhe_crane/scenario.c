/* The simulated truth (scenario.h). */
#include <math.h>

#include "scenario.h"

#define PLANT_CALLS_PER_DISTURBANCE 5 /* 20 ms */

/* Disturbance deviations per 20 ms value; an interval's mean has 1/sqrt(5)
   of them (mhe_sigma_w). */
static const double sigma_disturbance[MHE_ND] = {0.3, 0.1};

/* Uniform in (0, 1) from a 32-bit linear congruential generator. */
static double uniform(unsigned long* seed)
{
    *seed = (*seed * 1103515245UL + 12345UL) & 0xffffffffUL;
    return ((double)(*seed >> 8) + 0.5) / 16777216.0;
}

/* Standard normal (Box-Muller). */
static double normal(unsigned long* seed)
{
    const double u = uniform(seed), v = uniform(seed);
    return sqrt(-2 * log(u)) * cos(6.283185307179586 * v);
}

void scenario_start(scenario* sc, mhe* m)
{
    mhe_real guess[MHE_NX], low[MHE_NY_LOW];
    int i;
    sc->t = 0;
    for (i = 0; i < MHE_NX; ++i) sc->x[i] = 0;
    sc->x[MHE_XL] = (mhe_real)0.7;
    sc->disturbance_seed = 20121127UL;
    sc->noise_seed = 19790101UL;
    plant_init(&sc->plant);
    for (i = 0; i < MHE_NX; ++i) guess[i] = sc->x[i];
    guess[MHE_XT] += (mhe_real)0.01;
    guess[MHE_PHI] += (mhe_real)0.005;
    scenario_low(sc, low);
    mhe_init(m, guess, low);
}

void scenario_low(scenario* sc, mhe_real* low)
{
    int r;
    for (r = 0; r < MHE_NY_LOW; ++r)
        low[r] = (mhe_real)(sc->x[mhe_low_state[r]] + mhe_sigma_low[r] * normal(&sc->noise_seed));
}

int scenario_interval(scenario* sc, const mhe_real* u, mhe_real* high, mhe_real* phi_peak)
{
    mhe_real input[PLANT_NU];
    int j, i;
    input[0] = u[0];
    input[1] = u[1];
    *phi_peak = (mhe_real)fabs((double)sc->x[MHE_PHI]);
    for (j = 0; j < MHE_HIGH_RATE; ++j) {
        if (j % PLANT_CALLS_PER_DISTURBANCE == 0)
            for (i = 0; i < MHE_ND; ++i)
                input[MHE_NC + i] = (mhe_real)(sigma_disturbance[i] * normal(&sc->disturbance_seed));
        if (plant_integrate(&sc->plant, (plant_real)sc->t, sc->x, input, 0, sc->x, 0) != PLANT_STATUS_OK) return 0;
        sc->t += PLANT_HORIZON;
        if (fabs((double)sc->x[MHE_PHI]) > *phi_peak) *phi_peak = (mhe_real)fabs((double)sc->x[MHE_PHI]);
        high[j] = (mhe_real)(sc->x[MHE_OMEGA] + mhe_sigma_gyro * normal(&sc->noise_seed));
    }
    return 1;
}
