/* anim_bvh: the motion capture commands of fight-anim: `bvh` (a take's world
 * positions or its summary) and `import-bvh` (a mocap arm's move as an attack). */
#include "anim/anim.h"

#include "io/attack.h"
#include "mocap/bvh.h"
#include "io/json.h"
#include "base/mem.h"
#include "mocap/retarget.h"
#include "base/text.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void anim_bvh_warn(void *user, const char *message)
{
    fprintf(stderr, "%s: warning: %s\n", (const char *)user, message);
}

/* Loads a file, printing its warnings and errors under the command's name. */
static int anim_bvh_load(const char *cmd, const char *file, Bvh *bvh)
{
    BvhWarn warn = {anim_bvh_warn, (void *)cmd};
    Err e;
    if (bvh_load_file(bvh, file, &warn, &e)) {
        fprintf(stderr, "%s: %s\n", cmd, e.msg);
        return -1;
    }
    return 0;
}

/* A frame number argument, checked before the take is read (a usage error
 * should not cost a parse of a large file): a whole number from 0. */
static int anim_bvh_frame_arg(const char *cmd, const char *opt, const char *arg, int *frame)
{
    double v;
    if (anim_parse_number(arg, opt, &v))
        return -1;
    if (v != floor(v) || v < 0.0 || v > (double)BVH_MAX_FRAMES) {
        fprintf(stderr, "%s: %s %s: expected a frame number (a whole number from 0)\n", cmd, opt,
                arg);
        return -1;
    }
    *frame = (int)v;
    return 0;
}

/* ... and once it is read, one the take has. */
static int anim_bvh_frame_in(const char *cmd, const char *opt, int frame, const Bvh *bvh)
{
    if (frame < bvh->frame_count)
        return 0;
    fprintf(stderr, "%s: %s %d: expected a frame number from 0 to %d\n", cmd, opt, frame,
            bvh->frame_count - 1);
    return -1;
}

static void anim_bvh_info(const char *file, const Bvh *bvh)
{
    printf("file: %s\n", file);
    printf("joints: %d\n", bvh->joint_count - bvh->end_site_count);
    printf("end_sites: %d\n", bvh->end_site_count);
    printf("channels: %d\n", bvh->channel_count);
    printf("frames: %d\n", bvh->frame_count);
    char shortest[JSON_FLOAT_MAX];
    printf("frame_time_s: %s\n", json_format_float(shortest, bvh->frame_time));
    printf("frame_rate_hz: %.9g\n", 1.0 / (double)bvh->frame_time);
    printf("duration_s: %.9g\n", bvh_duration(bvh));
    for (int i = 0; i < bvh->joint_count; i++) {
        const BvhJoint *j = &bvh->joint[i];
        const char *parent = j->parent < 0 ? "-" : bvh->joint[j->parent].name;
        if (j->end_site) {
            printf("end_site: %s %s\n", j->name, parent);
            continue;
        }
        printf("joint: %s %s %d", j->name, parent, j->channel_count);
        for (int k = 0; k < j->channel_count; k++)
            printf(" %s", bvh_channel_name(j->channel[k]));
        printf("\n");
    }
}

static int anim_run_bvh(void *ctx, Cli *cli)
{
    (void)ctx;
    const char *cmd = cli->prog;
    const char *frame_arg = cli_string(cli, "--frame"), *time_arg = cli_string(cli, "--time");
    int end_sites = cli_flag(cli, "--end-sites"), info = cli_flag(cli, "--info");
    if (cli->npos > 1)
        return cli_fail(cli, "one FILE only (\"%s\" is extra)", cli->pos[1]);
    const char *file = cli->npos ? cli->pos[0] : NULL;
    if (!file)
        return cli_fail(cli, "FILE is missing");
    if (frame_arg && time_arg) {
        fprintf(stderr, "%s: --frame and --time exclude each other\n", cmd);
        return 2;
    }
    if (info && (frame_arg || time_arg || end_sites)) {
        fprintf(stderr, "%s: --info takes no --frame, --time or --end-sites\n", cmd);
        return 2;
    }
    double t = 0.0;
    int frame = 0;
    if (time_arg && anim_parse_number(time_arg, "--time", &t))
        return 2;
    if (frame_arg && anim_bvh_frame_arg(cmd, "--frame", frame_arg, &frame))
        return 2;
    Bvh *bvh = mem_alloc(sizeof *bvh);
    BvhPose *local = mem_alloc(sizeof *local), *world = mem_alloc(sizeof *world);
    int status = 1;
    if (!bvh || !local || !world) {
        fprintf(stderr, "%s: out of memory\n", cmd);
    } else if (anim_bvh_load(cmd, file, bvh) == 0) {
        if (info) {
            anim_bvh_info(file, bvh);
            status = 0;
        } else if (anim_bvh_frame_in(cmd, "--frame", frame, bvh)) {
            status = 2;
        } else {
            if (time_arg)
                bvh_at_time(bvh, t, local);
            else
                bvh_frame(bvh, frame, local);
            bvh_world(bvh, local, world);
            for (int i = 0; i < bvh->joint_count; i++) {
                if (bvh->joint[i].end_site && !end_sites)
                    continue;
                Vec3 p = world->position[i];
                printf("%s %.9g %.9g %.9g\n", bvh->joint[i].name, (double)p.x, (double)p.y,
                       (double)p.z);
            }
            status = 0;
        }
        bvh_free(bvh);
    }
    mem_free(bvh);
    mem_free(local);
    mem_free(world);
    if (status == 0 && fflush(stdout) != 0)
        status = 1;
    return status;
}

static const CliOption anim_bvh_options[] = {
    {"--frame", CLI_STRING, "N", "frame N, counted from 0 (default 0)", NULL, 0, 0, NULL, 0, 0,
     NULL},
    {"--time", CLI_STRING, "T",
     "T seconds into the take (frame i is at i * frame time):\n"
     "rotations SLERP and positions lerp between frames; T is\n"
     "clamped to the take",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--end-sites", CLI_FLAG, NULL,
     "also print the End Sites, each where it stands in the file,\n"
     "named after its parent: PARENT_End (\"Head_End\")",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--info", CLI_FLAG, NULL,
     "print the take's summary instead, one \"key: value\" a line:\n"
     "file, joints (ROOT and JOINTs), end_sites, channels (values\n"
     "per frame), frames, frame_time_s, frame_rate_hz, duration_s\n"
     "((frames - 1) * frame time), then a line per node in file\n"
     "order: \"joint: NAME PARENT COUNT CHANNEL...\" (PARENT \"-\"\n"
     "for the ROOT) or \"end_site: NAME PARENT\"",
     NULL, 0, 0, NULL, 0, 0, NULL},
    CLI_END,
};

const CliCommand anim_cmd_bvh = {
    "bvh", "world positions of a BVH take's joints, or its summary",
    "FILE [--frame N | --time T] [--end-sites]\n"
    "FILE --info",
    "Reads a BVH motion capture file (the whole file is checked) and prints one\n"
    "line per joint, ROOT and JOINTs in file order:\n"
    "  NAME X Y Z\n"
    "the joint's world position in the file's units, 9 significant digits.\n",
    anim_bvh_options,
    "A position channel replaces that component of the joint's OFFSET; rotation\n"
    "channels apply in the order listed (Zrotation Xrotation Yrotation is\n"
    "R = Rz * Rx * Ry). Warnings (lines after the declared frames) and errors\n"
    "(file:line: what was expected) go to stderr; an unreadable file exits 1.\n",
    anim_run_bvh};

/* ---- import-bvh ---- */

/* Splits "A,B,C" into three names in buf. */
static int anim_bvh_split_joints(const char *arg, char *buf, size_t size, const char *names[3])
{
    size_t len = strlen(arg);
    if (len + 1 > size)
        return -1;
    memcpy(buf, arg, len + 1);
    int n = 0;
    char *p = buf;
    for (;;) {
        char *comma = strchr(p, ',');
        if (n == 3 || *p == '\0' || *p == ',')
            return -1;
        names[n++] = p;
        if (!comma)
            break;
        *comma = '\0';
        p = comma + 1;
    }
    return n == 3 ? 0 : -1;
}

/* The default name: the file's base name without its extension, cut to fit. */
static void anim_bvh_default_name(const char *file, char out[ATTACK_NAME_MAX + 1])
{
    const char *base = strrchr(file, '/');
    base = base ? base + 1 : file;
    size_t len = strcspn(base, ".");
    if (len > ATTACK_NAME_MAX)
        len = ATTACK_NAME_MAX;
    memcpy(out, base, len);
    out[len] = '\0';
}

/* The retargeted arm at a frame, clamped to the rig with a warning per clamp. */
static void anim_bvh_key(const Bvh *bvh, const RetargetArm *arm, const Rig *rig, int frame,
                         Quat heading, const char *key, ArmPose *pose)
{
    static const char axes[3] = {'x', 'y', 'z'};
    BvhPose local, world;
    bvh_frame(bvh, frame, &local);
    bvh_world(bvh, &local, &world);
    ArmRot rot;
    retarget_arm_rot(arm, &world, heading, &rot);
    retarget_pose_from_rot(rig, &rot, pose);
    ArmPose raw = *pose;
    int changed[ARM_BONES * 3];
    if (pose_clamp(rig, pose, changed) == 0)
        return;
    for (int b = 0; b < ARM_BONES; b++)
        for (int a = 0; a < 3; a++) {
            if (!changed[b * 3 + a])
                continue;
            const float *from = &raw.deg[b].x, *to = &pose->deg[b].x;
            fprintf(stderr,
                    "fight-anim import-bvh: warning: %s (frame %d) %s.%c = %.9g is outside "
                    "[%g, %g], clamped to %.9g\n",
                    key, frame, pose_bone_name(b), axes[a], (double)from[a],
                    (double)rig->bone[b].min_deg[a], (double)rig->bone[b].max_deg[a],
                    (double)to[a]);
        }
}

static int anim_run_import_bvh(void *ctx, Cli *cli)
{
    (void)ctx;
    const char *cmd = cli->prog;
    const char *joints = cli_string(cli, "--joints"), *from_arg = cli_string(cli, "--from"),
               *to_arg = cli_string(cli, "--to"), *name = cli_string(cli, "--name"),
               *turn_arg = cli_string(cli, "--turn");
    if (cli->npos > 1)
        return cli_fail(cli, "one FILE only (\"%s\" is extra)", cli->pos[1]);
    const char *file = cli->npos ? cli->pos[0] : NULL;
    if (!file || !joints || !from_arg || !to_arg)
        return cli_fail(cli, "FILE, --joints, --from and --to are all needed");
    double turn = 0.0;
    int from = 0, to = 0;
    if ((turn_arg && anim_parse_number(turn_arg, "--turn", &turn)) ||
        anim_bvh_frame_arg(cmd, "--from", from_arg, &from) ||
        anim_bvh_frame_arg(cmd, "--to", to_arg, &to))
        return 2;
    char names_buf[3 * BVH_NAME_MAX + 3];
    const char *names[3];
    if (anim_bvh_split_joints(joints, names_buf, sizeof names_buf, names)) {
        fprintf(stderr, "%s: --joints \"%s\": expected three names, SHOULDER,ELBOW,WRIST\n", cmd,
                joints);
        return 2;
    }
    Attack attack;
    memset(&attack, 0, sizeof attack);
    attack.interp = INTERP_SLERP;
    if (name) {
        Err e;
        if (text_check_name(name, ATTACK_NAME_MAX, "--name", &e)) {
            fprintf(stderr, "%s: %s\n", cmd, e.msg);
            return 2;
        }
        memcpy(attack.name, name, strlen(name) + 1);
    } else {
        anim_bvh_default_name(file, attack.name);
    }
    Rig rig;
    Err e;
    if (rig_load_builtin(&rig, &e)) {
        fprintf(stderr, "%s: %s\n", cmd, e.msg);
        return 1;
    }
    Bvh *bvh = mem_alloc(sizeof *bvh);
    BvhPose *world = mem_alloc(sizeof *world), *local = mem_alloc(sizeof *local);
    int status = 1;
    RetargetArm arm;
    char *text = NULL;
    if (!bvh || !world || !local) {
        fprintf(stderr, "%s: out of memory\n", cmd);
    } else if (anim_bvh_load(cmd, file, bvh) == 0) {
        if (anim_bvh_frame_in(cmd, "--from", from, bvh) ||
            anim_bvh_frame_in(cmd, "--to", to, bvh)) {
            status = 2;
        } else if (retarget_arm_find(bvh, names[0], names[1], names[2], &arm, &e)) {
            fprintf(stderr, "%s: %s: %s\n", cmd, file, e.msg);
            status = 2;
        } else {
            /* One body frame for the whole move, the start's: our fighter's
             * body does not turn, so the mocap body's turn goes to the arm. */
            bvh_frame(bvh, from, local);
            bvh_world(bvh, local, world);
            /* A positive turn faces the fighter to the right of the root's
             * heading: about -Y. */
            Quat turn_q = quat_from_euler_deg(vec3_make(0.0f, (float)-turn, 0.0f));
            Quat heading = quat_mul(retarget_heading(world), turn_q);
            anim_bvh_key(bvh, &arm, &rig, from, heading, "start", &attack.start);
            anim_bvh_key(bvh, &arm, &rig, to, heading, "end", &attack.end);
            if (attack_check(&rig, &attack, &e))
                fprintf(stderr, "%s: %s\n", cmd, e.msg);
            else if (!(text = attack_to_json(&attack)))
                fprintf(stderr, "%s: out of memory\n", cmd);
            else
                status = fputs(text, stdout) < 0 || fflush(stdout) != 0;
        }
        bvh_free(bvh);
    }
    mem_free(text);
    mem_free(bvh);
    mem_free(world);
    mem_free(local);
    return status;
}

static const CliOption anim_import_bvh_options[] = {
    {"--joints", CLI_STRING, "S,E,W",
     "the shoulder, elbow and wrist joints (the wrist's first\n"
     "child, a joint or its End Site, points the hand)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--from", CLI_STRING, "F1", "the start frame", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--to", CLI_STRING, "F2", "the end frame", NULL, 0, 0, NULL, 0, 0, NULL},
    {"--name", CLI_STRING, "NAME", "the attack's name (default: FILE's base name)", NULL, 0, 0,
     NULL, 0, 0, NULL},
    {"--turn", CLI_STRING, "DEG",
     "the fighter faces DEG degrees to the right of the mocap\n"
     "root's heading (negative: to the left), for takes whose\n"
     "hips do not face the target, as in a side-on stance\n"
     "(default 0)",
     NULL, 0, 0, NULL, 0, 0, NULL},
    CLI_END,
};

const CliCommand anim_cmd_import_bvh = {
    "import-bvh", "a motion-captured arm's move as an attack",
    "FILE --joints SHOULDER,ELBOW,WRIST --from F1 --to F2\n"
    " [--name NAME] [--turn DEG]",
    "Retargets the arm of a BVH take onto the fighter's arm and prints the attack\n"
    "(fight-attack/1 JSON) whose start pose is frame F1 and end pose frame F2\n"
    "(frames counted from 0), interpolated with slerp.\n",
    anim_import_bvh_options,
    "Each bone of ours points where the mocap bone points and keeps the mocap\n"
    "joint's twist, in the fighter's frame: the mocap body's heading at F1 faces\n"
    "-Z, and a left arm is mirrored onto the right. Angles outside the rig's\n"
    "limits are clamped, with one warning each on stderr. See docs/animation.md,\n"
    "\"Motion capture (BVH)\", for the method.\n",
    anim_run_import_bvh};
