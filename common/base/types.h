/* types: the plain value types of the math, with no arithmetic.
 *
 * Vec3 (metres or a unitless direction), Quat ({x, y, z, w}, a rotation when
 * unit length) and Mat4 (column-major float[16], column vectors) are defined
 * here and only here, so that code compiled under other float rules (the
 * skinning paths built with -ffp-contract=fast) can name them without
 * including the simulation's headers, whose inline arithmetic must be compiled
 * under the simulation's rules (see common/sim/sim_fp.h). The operations on
 * them are in vec3.h, quat.h and mat4.h.
 */
#ifndef FIGHT_TYPES_H
#define FIGHT_TYPES_H

typedef struct Vec3 {
    float x, y, z;
} Vec3;

typedef struct Quat {
    float x, y, z, w;
} Quat;

/* Element (row r, column c) is m[c * 4 + r]; a point p maps to M * p. */
typedef struct Mat4 {
    float m[16];
} Mat4;

#endif
