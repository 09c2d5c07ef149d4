/* pose_file: arm poses in the forms people read and write: the JSON object of
 * the attack and rig files, and Euler angles back from rotations.
 *
 * fight_common, not the simulation: it reads JSON with cJSON and turns
 * rotations into Euler angles with libm (quat_conv.h).
 */
#ifndef FIGHT_POSE_FILE_H
#define FIGHT_POSE_FILE_H

#include "io/json.h"
#include "sim/pose.h"

/* Reads { "upper_arm": [x, y, z], "lower_arm": [...], "hand": [...] } (every
 * bone, no other key) at path in a JSON document; limits are not checked here. */
int pose_read_json(const JsonDoc *doc, const cJSON *obj, const char *path, ArmPose *pose, Err *e);

/* Euler angles of each bone's rotation (the inverse of pose_to_rot up to the
 * many Euler triples that give one rotation). */
void pose_from_rot(const ArmRot *rot, ArmPose *pose);

#endif
