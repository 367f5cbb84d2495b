/* The simulated truth of the MHE examples: the crane of models/crane_mhe.irk
   integrated by a fine-step radau5 plant (plant_integrator.h, 4 steps per
   high-rate period) under random disturbances, piecewise constant over 20 ms
   (finer than the estimator's one value per interval: model mismatch), and
   the sensors' samples with Gaussian noise of mhe.h's deviations. Two seeded
   streams, one for the disturbances and one for the noise, so that runs that
   read no sensors see the same disturbances. */
#ifndef SCENARIO_H
#define SCENARIO_H

#include "mhe.h"
#include "plant_integrator.h"

typedef struct scenario_ {
    double t;
    mhe_real x[MHE_NX];           /* the true state */
    unsigned long disturbance_seed, noise_seed;
    plant_memory plant;
} scenario;

/* At rest with the load 0.7 below the trolley; and the estimator m started
   1 cm and 5 mrad off it, with the low-rate samples at the start. */
void scenario_start(scenario* sc, mhe* m);
/* The sensors now: the low-rate samples low[NY_LOW]. */
void scenario_low(scenario* sc, mhe_real* low);
/* One interval (0.1 s) with the controls u[NC] held: the high-rate samples
   high[HIGH_RATE] of the gyro (sample j at (j + 1) / HIGH_RATE of the interval)
   and the largest |phi| reached (phi_peak). Returns 0 when the plant failed. */
int scenario_interval(scenario* sc, const mhe_real* u, mhe_real* high, mhe_real* phi_peak);

#endif
