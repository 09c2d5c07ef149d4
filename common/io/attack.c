/* attack: the attack file format, validation and derived stats (see attack.h). */
#include "io/attack.h"

#include "io/json.h"
#include "base/mem.h"
#include "io/pose_file.h"
#include "base/text.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int attack_check(const Rig *rig, const Attack *a, Err *e)
{
    int rc = text_check_name(a->name, ATTACK_NAME_MAX, "attack name", e);
    if (rc)
        return rc;
    if (a->interp != INTERP_SLERP && a->interp != INTERP_NLERP)
        return err_set(e, ERR_INVALID, "interp must be slerp or nlerp");
    if ((rc = pose_check(rig, &a->start, "start", NULL, e)) ||
        (rc = pose_check(rig, &a->end, "end", NULL, e)))
        return rc;
    return ERR_OK;
}

static int attack_read_pose(const Rig *rig, const JsonDoc *doc, const char *key, ArmPose *pose,
                            Err *e)
{
    int rc = pose_read_json(doc, cJSON_GetObjectItemCaseSensitive(doc->root, key), key, pose, e);
    if (rc)
        return rc;
    int bad = 0;
    if ((rc = pose_check(rig, pose, key, &bad, e))) {
        /* Point at the offending number's line. */
        char path[JSON_PATH_MAX], item[JSON_PATH_MAX];
        json_path_key(path, key, pose_bone_name(bad / 3));
        json_path_index(item, path, bad % 3);
        int line = json_line_of(doc->text, doc->len, item);
        if (line > 0)
            err_prefix(e, "%s:%d", doc->source, line);
        else
            err_prefix(e, "%s", doc->source);
    }
    return rc;
}

int attack_parse(const Rig *rig, const char *text, size_t len, const char *source, Attack *out,
                 Err *e)
{
    static const char *const keys[] = {"format", "name", "interp", "start", "end", NULL};
    memset(out, 0, sizeof *out);
    JsonDoc doc;
    int rc = json_doc_parse(&doc, text, len, source, e);
    if (rc)
        return rc;
    const cJSON *root = doc.root;
    char buf[64];
    if ((rc = json_check_object(&doc, root, "", keys, keys, e)) ||
        (rc = json_check_format(&doc, ATTACK_FORMAT, e)))
        goto done;
    if ((rc = json_get_string(&doc, cJSON_GetObjectItemCaseSensitive(root, "name"), "name",
                              out->name, ATTACK_NAME_MAX, e)))
        goto done;
    {
        Err name_err;
        if ((rc = text_check_name(out->name, ATTACK_NAME_MAX, "attack name", &name_err))) {
            rc = json_fail(&doc, "name", e, rc, "%s", name_err.msg);
            goto done;
        }
    }
    if ((rc = json_get_string(&doc, cJSON_GetObjectItemCaseSensitive(root, "interp"), "interp", buf,
                              sizeof buf - 1, e)))
        goto done;
    if (pose_interp_find(buf, &out->interp)) {
        rc = json_fail(&doc, "interp", e, ERR_INVALID, "\"%s\" is not \"slerp\" or \"nlerp\"", buf);
        goto done;
    }
    if ((rc = attack_read_pose(rig, &doc, "start", &out->start, e)) ||
        (rc = attack_read_pose(rig, &doc, "end", &out->end, e)))
        goto done;
done:
    json_doc_free(&doc);
    return rc;
}

int attack_load_file(const Rig *rig, const char *path, Attack *out, Err *e)
{
    char *text;
    size_t len;
    int rc = json_read_file(path, &text, &len, e);
    if (rc)
        return rc;
    rc = attack_parse(rig, text, len, path, out, e);
    mem_free(text);
    return rc;
}

/* Writes `"key": { "upper_arm": [x, y, z], ... }` with the shortest exact numbers. */
static int attack_format_pose(char *out, size_t size, const char *key, const char *pad,
                              const ArmPose *p)
{
    char v[ARM_BONES][3][JSON_FLOAT_MAX];
    for (int b = 0; b < ARM_BONES; b++) {
        json_format_float(v[b][0], p->deg[b].x);
        json_format_float(v[b][1], p->deg[b].y);
        json_format_float(v[b][2], p->deg[b].z);
    }
    return snprintf(out, size,
                    "  \"%s\":%s { \"upper_arm\": [%s, %s, %s], \"lower_arm\": [%s, %s, %s], "
                    "\"hand\": [%s, %s, %s] }",
                    key, pad, v[0][0], v[0][1], v[0][2], v[1][0], v[1][1], v[1][2], v[2][0],
                    v[2][1], v[2][2]);
}

char *attack_to_json(const Attack *a)
{
    /* Laid out as in the design, one pose a line; the name escaped by cJSON. */
    mem_init();
    cJSON *name = cJSON_CreateString(a->name);
    char *quoted = name ? cJSON_PrintUnformatted(name) : NULL;
    cJSON_Delete(name);
    if (!quoted)
        return NULL;
    char start[512], end[512];
    attack_format_pose(start, sizeof start, "start", "", &a->start);
    attack_format_pose(end, sizeof end, "end", "  ", &a->end);
    size_t size = strlen(quoted) + sizeof start + sizeof end + 128;
    char *text = mem_alloc(size);
    if (text)
        snprintf(text, size,
                 "{\n  \"format\": \"%s\",\n  \"name\": %s,\n  \"interp\": \"%s\",\n%s,\n%s\n}\n",
                 ATTACK_FORMAT, quoted, pose_interp_name(a->interp), start, end);
    mem_free(quoted);
    return text;
}

/* Stats are printed with 9 significant digits, like every number fight-anim prints. */
static int attack_add_float9(cJSON *o, const char *key, float v)
{
    char buf[JSON_FLOAT_MAX];
    snprintf(buf, sizeof buf, "%.9g", (double)v);
    return cJSON_AddRawToObject(o, key, buf) ? ERR_OK : ERR_NOMEM;
}

char *attack_stats_to_json(const AttackStats *s)
{
    mem_init();
    cJSON *o = cJSON_CreateObject();
    char *text = NULL;
    if (o && cJSON_AddNumberToObject(o, "startup_ticks", s->startup_ticks) &&
        cJSON_AddNumberToObject(o, "active_ticks", s->active_ticks) &&
        cJSON_AddNumberToObject(o, "recovery_ticks", s->recovery_ticks) &&
        !attack_add_float9(o, "reach_m", s->reach_m) &&
        !attack_add_float9(o, "peak_tip_speed_mps", s->peak_tip_speed_mps) &&
        cJSON_AddNumberToObject(o, "damage", s->damage) &&
        (s->contact_zone >= 0
             ? cJSON_AddStringToObject(o, "contact", rig_hurt_name(s->contact_zone))
             : cJSON_AddNullToObject(o, "contact")) &&
        cJSON_AddNumberToObject(o, "contact_tick", s->contact_tick) &&
        !attack_add_float9(o, "contact_speed_mps", s->contact_speed_mps))
        text = cJSON_PrintUnformatted(o);
    cJSON_Delete(o);
    return text;
}
