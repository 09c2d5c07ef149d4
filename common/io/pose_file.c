/* pose_file: poses in the forms people read and write (see pose_file.h). */
#include "io/pose_file.h"

#include "io/quat_conv.h"

int pose_read_json(const JsonDoc *doc, const cJSON *obj, const char *path, ArmPose *pose, Err *e)
{
    static const char *const bones[] = {"upper_arm", "lower_arm", "hand", NULL};
    int rc = json_check_object(doc, obj, path, bones, bones, e);
    if (rc)
        return rc;
    char child[JSON_PATH_MAX];
    for (int b = 0; b < ARM_BONES; b++) {
        json_path_key(child, path, bones[b]);
        rc = json_get_vec3(doc, cJSON_GetObjectItemCaseSensitive(obj, bones[b]), child,
                           &pose->deg[b], e);
        if (rc)
            return rc;
    }
    return ERR_OK;
}

void pose_from_rot(const ArmRot *rot, ArmPose *pose)
{
    for (int b = 0; b < ARM_BONES; b++)
        pose->deg[b] = quat_to_euler_deg(rot->q[b]);
}
