/* anim_attack: `fight-anim attack`, an attack file's validation and stats. */
#include "anim/anim.h"

#include "io/attack.h"
#include "base/file.h"
#include "io/json.h"
#include "base/mem.h"

#include <string.h>

static int anim_load_rig(const char *path, Rig *rig)
{
    Err e;
    int rc = path ? rig_load_file(rig, path, &e) : rig_load_builtin(rig, &e);
    if (rc)
        fprintf(stderr, "fight-anim: %s\n", e.msg);
    return rc;
}

/* An attack from path, or from standard input for "-" (named "stdin" in
 * messages: "stdin:6: end.hand.x = 410 is outside [-90, 90]"). */
static int anim_load_attack(const Rig *rig, const char *path, Attack *out, Err *e)
{
    if (strcmp(path, "-") != 0)
        return attack_load_file(rig, path, out, e);
    char *text;
    size_t len;
    int rc = file_read_stream(stdin, "stdin", JSON_MAX_TEXT, &text, &len, e);
    if (rc)
        return rc;
    rc = attack_parse(rig, text, len, "stdin", out, e);
    mem_free(text);
    return rc;
}

static int anim_run_attack(void *ctx, Cli *cli)
{
    (void)ctx;
    const char *after = cli_string(cli, "--after"), *rig_path = cli_string(cli, "--rig");
    int print_attack = cli_flag(cli, "--normalized");
    if (cli->npos > 1)
        return cli_fail(cli, "one FILE only (\"%s\" is extra)", cli->pos[1]);
    if (cli->npos == 0)
        return cli_fail(cli, "FILE is missing");
    const char *file = cli->pos[0];
    if (after && strcmp(file, "-") == 0 && strcmp(after, "-") == 0)
        return cli_fail(cli, "FILE and --after cannot both be standard input");
    Rig rig;
    if (anim_load_rig(rig_path, &rig))
        return 1;
    Attack attack, prev;
    Err e;
    if (anim_load_attack(&rig, file, &attack, &e)) {
        fprintf(stderr, "fight-anim: %s\n", e.msg);
        return 1;
    }
    if (after && anim_load_attack(&rig, after, &prev, &e)) {
        fprintf(stderr, "fight-anim: %s\n", e.msg);
        return 1;
    }
    AttackStats stats;
    attack_stats(&rig, &attack, after ? &prev.end : NULL, &stats);
    char *text = print_attack ? attack_to_json(&attack) : attack_stats_to_json(&stats);
    if (!text) {
        fprintf(stderr, "fight-anim: out of memory\n");
        return 1;
    }
    /* The attack's file form ends with its newline; the stats line does not. */
    fputs(text, stdout);
    if (!print_attack)
        fputc('\n', stdout);
    mem_free(text);
    return fflush(stdout) == 0 ? 0 : 1;
}

static const CliOption anim_attack_options[] = {
    {"--after", CLI_PATH, "PREV", "startup measured from PREV's end pose (a chain), not from rest",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--rig", CLI_PATH, "RIG", "use another rig file instead of the built-in data/rig/arm.json",
     NULL, 0, 0, NULL, 0, 0, NULL},
    {"--normalized", CLI_FLAG, NULL, "print the attack itself, re-serialised, instead of its stats",
     NULL, 0, 0, NULL, 0, 0, NULL},
    CLI_END,
};

const CliCommand anim_cmd_attack = {
    "attack", "validate an attack file and print its derived stats",
    "FILE [--after PREV] [--rig RIG] [--normalized]",
    "Validates FILE (fight-attack/1 JSON; - reads standard input) against the rig's\n"
    "joint limits and the format's rules, and prints its stats as one JSON object:\n"
    "  startup_ticks, active_ticks, recovery_ticks (60 Hz ticks),\n"
    "  reach_m (farthest blade tip from the shoulder), peak_tip_speed_mps,\n"
    "  damage (against a standing opponent at the standard distance), and\n"
    "  contact (\"upper_arm\", \"lower_arm\", \"hand\", \"torso\", \"head\" or null),\n"
    "  contact_tick, contact_speed_mps. They come from the combat code: the attack\n"
    "  played in a match against a dummy standing idle at rest.\n"
    "An invalid file prints the problem with file:line and key path, exit status 1.\n",
    anim_attack_options, NULL, anim_run_attack};
