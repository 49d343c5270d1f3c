/* Ground frame of the CoM/ZMP control layer (paper IV-A, Fig. 8): on the support sole in
 * single support, at the mid-point of the soles with the averaged yaw in double support. */
#include <math.h>

#include "ground_frame.h"
#include "rotation.h"

SupportPhase support_phase(int contact_R, int contact_L)
{
    if (contact_R && contact_L)
        return PHASE_DS;
    if (contact_R)
        return PHASE_SS_R;
    if (contact_L)
        return PHASE_SS_L;
    return PHASE_NONE;
}

void ground_origin(SupportPhase phase, const double sole_p[2][3], double o[3])
{
    for (int k = 0; k < 3; k++) {
        if (phase == PHASE_SS_R)
            o[k] = sole_p[0][k];
        else if (phase == PHASE_SS_L)
            o[k] = sole_p[1][k];
        else
            o[k] = 0.5 * (sole_p[0][k] + sole_p[1][k]);
    }
}

void ground_frame_from_soles(SupportPhase phase, const double sole_p[2][3],
                             const double sole_R[2][9], GroundFrame *g)
{
    ground_origin(phase, sole_p, g->o);
    const double yaw_R = rot_yaw(sole_R[0]), yaw_L = rot_yaw(sole_R[1]);
    if (phase == PHASE_SS_R)
        g->yaw = yaw_R;
    else if (phase == PHASE_SS_L)
        g->yaw = yaw_L;
    else /* the average on the circle, so that feet at +-179 degrees average to 180, not 0 */
        g->yaw = yaw_R + 0.5 * wrap_angle(yaw_L - yaw_R);
}

void ground_to_local(const GroundFrame *g, const double p_world[3], double p_local[3])
{
    const double c = cos(g->yaw), s = sin(g->yaw);
    const double dx = p_world[0] - g->o[0], dy = p_world[1] - g->o[1], dz = p_world[2] - g->o[2];
    p_local[0] = c * dx + s * dy;
    p_local[1] = -s * dx + c * dy;
    p_local[2] = dz;
}

void ground_to_world(const GroundFrame *g, const double p_local[3], double p_world[3])
{
    const double c = cos(g->yaw), s = sin(g->yaw);
    const double x = p_local[0], y = p_local[1], z = p_local[2];
    p_world[0] = c * x - s * y + g->o[0];
    p_world[1] = s * x + c * y + g->o[1];
    p_world[2] = z + g->o[2];
}
