/* The QP solver's sizes and real type for this example (qp.h): the condensed
   QP of the NMPC in its 20 control increments, with the state bounds of the
   ten shooting nodes as general rows. */
#ifndef QP_CONFIG_H
#define QP_CONFIG_H

#include "nmpc_config.h"

#define QP_REAL nmpc_real
#define QP_NV NMPC_NV
#define QP_NA NMPC_NA
#define QP_SQRT NMPC_SQRT

#endif
