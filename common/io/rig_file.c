/* rig_file: reading the rig file (see rig_file.h). */
#include "io/rig_file.h"

#include "io/json.h"
#include "base/mem.h"
#include "io/pose_file.h"

#include <math.h>
#include <string.h>

extern const char rig_builtin_json[];
extern const unsigned long rig_builtin_json_len;

static int rig_read_positive(const JsonDoc *doc, const cJSON *obj, const char *path,
                             const char *key, float max, float *out, Err *e)
{
    char child[JSON_PATH_MAX];
    json_path_key(child, path, key);
    double v;
    int rc = json_get_number(doc, cJSON_GetObjectItemCaseSensitive(obj, key), child, &v, e);
    if (rc)
        return rc;
    if (!(v > 0.0) || v > max)
        return json_fail(doc, child, e, ERR_RANGE, "%g is outside (0, %g]", v, (double)max);
    *out = (float)v;
    return ERR_OK;
}

static int rig_read_bone(const JsonDoc *doc, const cJSON *obj, const char *path, int index,
                         RigBone *bone, Err *e)
{
    static const char *const keys[] = {"name",       "length", "top_speed_dps",
                                       "accel_dps2", "limits", NULL};
    static const char *const axes[] = {"x", "y", "z", NULL};
    int rc = json_check_object(doc, obj, path, keys, keys, e);
    if (rc)
        return rc;
    char child[JSON_PATH_MAX];
    json_path_key(child, path, "name");
    rc = json_get_string(doc, cJSON_GetObjectItemCaseSensitive(obj, "name"), child, bone->name,
                         SKEL_NAME_MAX - 1, e);
    if (rc)
        return rc;
    if (strcmp(bone->name, pose_bone_name(index)) != 0)
        return json_fail(doc, child, e, ERR_INVALID,
                         "expected \"%s\" (bones go upper_arm, "
                         "lower_arm, hand)",
                         pose_bone_name(index));
    if ((rc = rig_read_positive(doc, obj, path, "length", 5.0f, &bone->length_m, e)) ||
        (rc = rig_read_positive(doc, obj, path, "top_speed_dps", 100000.0f, &bone->top_speed_dps,
                                e)) ||
        (rc = rig_read_positive(doc, obj, path, "accel_dps2", 10000000.0f, &bone->accel_dps2, e)))
        return rc;
    char lpath[JSON_PATH_MAX];
    json_path_key(lpath, path, "limits");
    const cJSON *limits = cJSON_GetObjectItemCaseSensitive(obj, "limits");
    if ((rc = json_check_object(doc, limits, lpath, axes, axes, e)))
        return rc;
    for (int a = 0; a < 3; a++) {
        json_path_key(child, lpath, axes[a]);
        const cJSON *range = cJSON_GetObjectItemCaseSensitive(limits, axes[a]);
        if (!cJSON_IsArray(range) || cJSON_GetArraySize(range) != 2)
            return json_fail(doc, child, e, ERR_INVALID, "expected [min, max] in degrees");
        double lo, hi;
        char ipath[JSON_PATH_MAX];
        json_path_index(ipath, child, 0);
        if ((rc = json_get_number(doc, range->child, ipath, &lo, e)))
            return rc;
        json_path_index(ipath, child, 1);
        if ((rc = json_get_number(doc, range->child->next, ipath, &hi, e)))
            return rc;
        if (lo > hi || lo < -360.0 || hi > 360.0)
            return json_fail(doc, child, e, ERR_RANGE,
                             "[%g, %g] must have min <= max within [-360, 360]", lo, hi);
        bone->min_deg[a] = (float)lo;
        bone->max_deg[a] = (float)hi;
    }
    return ERR_OK;
}

static int rig_read_capsule(const JsonDoc *doc, const cJSON *obj, const char *path, Capsule *c,
                            Err *e)
{
    static const char *const keys[] = {"from", "to", "radius", NULL};
    int rc = json_check_object(doc, obj, path, keys, keys, e);
    if (rc)
        return rc;
    char child[JSON_PATH_MAX];
    json_path_key(child, path, "from");
    if ((rc = json_get_vec3(doc, cJSON_GetObjectItemCaseSensitive(obj, "from"), child, &c->a, e)))
        return rc;
    json_path_key(child, path, "to");
    if ((rc = json_get_vec3(doc, cJSON_GetObjectItemCaseSensitive(obj, "to"), child, &c->b, e)))
        return rc;
    return rig_read_positive(doc, obj, path, "radius", 2.0f, &c->radius, e);
}

static int rig_build_skeleton(Rig *rig, Err *e)
{
    /* Node i is bone i (pose.h): the upper arm is the root, at the shoulder
     * anchor (which never turns), then the weapon. */
    Skel *s = &rig->skel;
    skel_init(s);
    Quat id = quat_identity();
    int rc;
    if ((rc = skel_add(s, rig->bone[ARM_UPPER].name, -1, rig->shoulder, id, e)) < 0 ||
        (rc = skel_add(s, rig->bone[ARM_LOWER].name, ARM_UPPER,
                       vec3_make(0, -rig->bone[ARM_UPPER].length_m, 0), id, e)) < 0 ||
        (rc = skel_add(s, rig->bone[ARM_HAND].name, ARM_LOWER,
                       vec3_make(0, -rig->bone[ARM_LOWER].length_m, 0), id, e)) < 0)
        return rc;
    /* The weapon bone extends along its -Y like the others: turn -Y onto the blade. */
    rig->weapon_bind = quat_from_to(vec3_make(0, -1, 0), rig->blade_dir);
    if ((rc = skel_add(s, "weapon", ARM_HAND, rig->grip, rig->weapon_bind, e)) < 0)
        return rc;
    return ERR_OK;
}

int rig_parse(Rig *rig, const char *text, size_t len, const char *source, Err *e)
{
    static const char *const keys[] = {"format", "shoulder", "bones", "weapon",
                                       "rest",   "guard",    "body",  NULL};
    static const char *const weapon_keys[] = {"grip", "direction", "length", NULL};
    static const char *const body_keys[] = {"torso", "head", "arm_radius", NULL};
    memset(rig, 0, sizeof *rig);
    JsonDoc doc;
    int rc = json_doc_parse(&doc, text, len, source, e);
    if (rc)
        return rc;
    const cJSON *root = doc.root;
    const cJSON *bones, *weapon, *body;
    if ((rc = json_check_object(&doc, root, "", keys, keys, e)) ||
        (rc = json_check_format(&doc, RIG_FORMAT, e)))
        goto done;
    if ((rc = json_get_vec3(&doc, cJSON_GetObjectItemCaseSensitive(root, "shoulder"), "shoulder",
                            &rig->shoulder, e)))
        goto done;
    bones = cJSON_GetObjectItemCaseSensitive(root, "bones");
    if (!cJSON_IsArray(bones) || cJSON_GetArraySize(bones) != ARM_BONES) {
        rc = json_fail(&doc, "bones", e, ERR_INVALID, "expected an array of %d bones", ARM_BONES);
        goto done;
    }
    {
        int i = 0;
        char path[JSON_PATH_MAX];
        for (const cJSON *b = bones->child; b; b = b->next, i++) {
            json_path_index(path, "bones", i);
            if ((rc = rig_read_bone(&doc, b, path, i, &rig->bone[i], e)))
                goto done;
        }
    }
    weapon = cJSON_GetObjectItemCaseSensitive(root, "weapon");
    if ((rc = json_check_object(&doc, weapon, "weapon", weapon_keys, weapon_keys, e)) ||
        (rc = json_get_vec3(&doc, cJSON_GetObjectItemCaseSensitive(weapon, "grip"), "weapon.grip",
                            &rig->grip, e)) ||
        (rc = json_get_vec3(&doc, cJSON_GetObjectItemCaseSensitive(weapon, "direction"),
                            "weapon.direction", &rig->blade_dir, e)) ||
        (rc = rig_read_positive(&doc, weapon, "weapon", "length", 5.0f, &rig->blade_length_m, e)))
        goto done;
    if (!(vec3_length(rig->blade_dir) > 1e-6f)) {
        rc = json_fail(&doc, "weapon.direction", e, ERR_RANGE, "must not be zero");
        goto done;
    }
    rig->blade_dir = vec3_normalize(rig->blade_dir);
    body = cJSON_GetObjectItemCaseSensitive(root, "body");
    if ((rc = json_check_object(&doc, body, "body", body_keys, body_keys, e)) ||
        (rc = rig_read_capsule(&doc, cJSON_GetObjectItemCaseSensitive(body, "torso"), "body.torso",
                               &rig->torso, e)) ||
        (rc = rig_read_capsule(&doc, cJSON_GetObjectItemCaseSensitive(body, "head"), "body.head",
                               &rig->head, e)) ||
        (rc = rig_read_positive(&doc, body, "body", "arm_radius", 1.0f, &rig->arm_radius_m, e)))
        goto done;
    if ((rc = pose_read_json(&doc, cJSON_GetObjectItemCaseSensitive(root, "rest"), "rest",
                             &rig->rest, e)) ||
        (rc = pose_read_json(&doc, cJSON_GetObjectItemCaseSensitive(root, "guard"), "guard",
                             &rig->guard, e)))
        goto done;
    if ((rc = pose_check(rig, &rig->rest, "rest", NULL, e)) ||
        (rc = pose_check(rig, &rig->guard, "guard", NULL, e))) {
        err_prefix(e, "%s", source);
        goto done;
    }
    if ((rc = rig_build_skeleton(rig, e)))
        err_prefix(e, "%s", source);
done:
    json_doc_free(&doc);
    return rc;
}

int rig_load_file(Rig *rig, const char *path, Err *e)
{
    char *text;
    size_t len;
    int rc = json_read_file(path, &text, &len, e);
    if (rc)
        return rc;
    rc = rig_parse(rig, text, len, path, e);
    mem_free(text);
    return rc;
}

const char *rig_builtin_text(void)
{
    return rig_builtin_json;
}

int rig_load_builtin(Rig *rig, Err *e)
{
    return rig_parse(rig, rig_builtin_json, (size_t)rig_builtin_json_len, "data/rig/arm.json", e);
}
