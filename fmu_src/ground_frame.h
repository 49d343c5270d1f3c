/* Ground frame for CoM/ZMP control (paper IV-A, Fig. 8; docs/controller.md 2.3-2.4). */
#ifndef GROUND_FRAME_H
#define GROUND_FRAME_H

typedef enum { PHASE_DS = 0, PHASE_SS_R = 1, PHASE_SS_L = 2, PHASE_NONE = 3 } SupportPhase;

typedef struct {
    double o[3];    /* origin on the ground, world */
    double yaw;     /* x axis direction; z is vertical */
} GroundFrame;

SupportPhase support_phase(int contact_R, int contact_L);
/* Origin and yaw from the sole poses by the rule of the phase. */
void ground_frame_from_soles(SupportPhase phase, const double sole_p[2][3],
                             const double sole_R[2][9], GroundFrame *g);
/* The origin alone (the rule applied to other soles, e.g. those of the previous tick). */
void ground_origin(SupportPhase phase, const double sole_p[2][3], double o[3]);
void ground_to_local(const GroundFrame *g, const double p_world[3], double p_local[3]);
void ground_to_world(const GroundFrame *g, const double p_local[3], double p_world[3]);

#endif
