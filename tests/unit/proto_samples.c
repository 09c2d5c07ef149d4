/* proto_samples: see proto_samples.h. */
#include "proto_samples.h"

#include <stdio.h>
#include <string.h>

static void sample_attack(Attack *a, const char *name)
{
    memset(a, 0, sizeof *a);
    snprintf(a->name, sizeof a->name, "%s", name);
    a->interp = INTERP_NLERP;
    for (int b = 0; b < ARM_BONES; b++) {
        a->start.deg[b] = vec3_make(10.5f * (float)(b + 1), -20.25f, 0.0f);
        a->end.deg[b] = vec3_make(-5.0f, 1e-3f * (float)b, -0.0f);
    }
}

static void sample_stats(AttackStats *s)
{
    s->startup_ticks = 12;
    s->active_ticks = 9;
    s->recovery_ticks = 13;
    s->reach_m = 1.41646957f;
    s->peak_tip_speed_mps = 38.5f;
    s->damage = 36;
    s->contact_zone = -1;
    s->contact_tick = -1;
    s->contact_speed_mps = 0.0f;
}

int proto_samples(ProtoMsg *out, int max)
{
    ProtoMsg m[PROTO_SAMPLES_MAX];
    int n = 0;
    memset(m, 0, sizeof m);
    for (int i = 0; i < PROTO_SAMPLES_MAX; i++)
        m[i].request_id = 0x01020304u + (uint32_t)i * 0x10101u;

    m[n].type = PROTO_HELLO;
    m[n].u.hello.version = PROTO_VERSION;
    snprintf(m[n].u.hello.software, sizeof m[n].u.hello.software, "fight-bot");
    snprintf(m[n].u.hello.software_version, sizeof m[n].u.hello.software_version, "0.1.0");
    n++;
    m[n].type = PROTO_HELLO_OK;
    m[n].u.hello_ok.version = 0xBEEF;
    memset(m[n].u.hello_ok.software, 'x', PROTO_MAX_SOFTWARE); /* a full-length string */
    for (int i = 0; i < PROTO_CHALLENGE_BYTES; i++)
        m[n].u.hello_ok.challenge[i] = (uint8_t)(0xC0 ^ i);
    m[n].u.hello_ok.rate = 100;
    m[n].u.hello_ok.burst = 200;
    n++;
    m[n].type = PROTO_ERROR;
    m[n].u.error.code = PROTO_E_DENIED;
    m[n].u.error.request_type = PROTO_ATTACK_DELETE;
    snprintf(m[n].u.error.text, sizeof m[n].u.error.text, "attack 3 belongs to another player");
    n++;
    m[n].type = PROTO_ERROR;
    m[n].u.error.code = PROTO_E_NO_PLAYER;
    m[n].u.error.request_type = PROTO_LOGIN;
    snprintf(m[n].u.error.text, sizeof m[n].u.error.text, "there is no player \"bob\" here");
    n++;
    m[n].type = PROTO_REGISTER;
    snprintf(m[n].u.auth.name, sizeof m[n].u.auth.name, "Zoë");
    for (int i = 0; i < PROTO_KEY_BYTES; i++)
        m[n].u.auth.public_key[i] = (uint8_t)(i * 7 + 1);
    for (int i = 0; i < PROTO_SIG_BYTES; i++)
        m[n].u.auth.signature[i] = (uint8_t)(i * 3);
    n++;
    m[n].type = PROTO_REGISTER_OK;
    m[n].u.player.player_id = 42;
    m[n].u.player.created = 1;
    n++;
    m[n].type = PROTO_LOGIN;
    memset(m[n].u.auth.name, 'a', PROTO_MAX_NAME); /* a full-length name */
    for (int i = 0; i < PROTO_SIG_BYTES; i++)
        m[n].u.auth.signature[i] = (uint8_t)(255 - i);
    n++;
    m[n].type = PROTO_LOGIN_OK;
    m[n].u.player.player_id = 0x7FFFFFFFFFFFFFFFull;
    n++;
    m[n].type = PROTO_ATTACK_SAVE;
    m[n].write_id = 0x7FFFFFFFFFFFFFFFull; /* the largest write id */
    m[n].u.save.attack_id = 7;
    m[n].u.save.privacy = PROTO_PRIVACY_KEEP;
    sample_attack(&m[n].u.save.attack, "Overhead Cleave");
    n++;
    m[n].type = PROTO_ATTACK_SAVE;
    m[n].write_id = 1;
    m[n].u.save.privacy = PROTO_PRIVACY_PRIVATE;
    sample_attack(&m[n].u.save.attack, "Private Cut");
    n++;
    m[n].type = PROTO_ATTACK_SAVED;
    m[n].u.saved.attack_id = 7;
    m[n].u.saved.shared = 1;
    sample_stats(&m[n].u.saved.stats);
    n++;
    m[n].type = PROTO_ATTACK_GET;
    m[n].u.id.id = 123456789;
    n++;
    m[n].type = PROTO_ATTACK;
    m[n].u.attack.attack_id = 9;
    snprintf(m[n].u.attack.owner, sizeof m[n].u.attack.owner, "bob");
    sample_attack(&m[n].u.attack.attack, "Thrust");
    sample_stats(&m[n].u.attack.stats);
    m[n].u.attack.stats.contact_zone = HURT_HEAD;
    m[n].u.attack.stats.contact_tick = 3;
    n++;
    m[n].type = PROTO_ATTACK_LIST;
    m[n].u.list.which = PROTO_LIST_SHARED;
    m[n].u.list.after_id = 100;
    m[n].u.list.limit = PROTO_LIST_MAX;
    n++;
    m[n].type = PROTO_ATTACK_LIST_OK;
    m[n].u.list_ok.next_after = 3;
    m[n].u.list_ok.count = 3;
    for (int i = 0; i < 3; i++) {
        m[n].u.list_ok.entry[i].attack_id = (uint64_t)i + 1;
        snprintf(m[n].u.list_ok.entry[i].name, sizeof m[n].u.list_ok.entry[i].name, "cut %d", i);
        snprintf(m[n].u.list_ok.entry[i].owner, sizeof m[n].u.list_ok.entry[i].owner, "p%d", i);
        m[n].u.list_ok.entry[i].shared = (uint8_t)(i & 1);
        sample_stats(&m[n].u.list_ok.entry[i].stats);
        m[n].u.list_ok.entry[i].stats.damage = i;
    }
    m[n].u.list_ok.entry[2].stats.contact_zone = HURT_LOWER_ARM;
    n++;
    m[n].type = PROTO_ATTACK_DELETE;
    m[n].write_id = 0x0123456789ABCDEFull;
    m[n].u.id.id = 5;
    n++;
    m[n].type = PROTO_OK;
    n++;
    m[n].type = PROTO_LOADOUT_SET;
    m[n].write_id = 99;
    m[n].u.loadout.count = PROTO_LOADOUT_MAX;
    for (int i = 0; i < PROTO_LOADOUT_MAX; i++)
        m[n].u.loadout.attack_id[i] = (uint64_t)(10 + i);
    n++;
    m[n].type = PROTO_LOADOUT_GET;
    n++;
    m[n].type = PROTO_LOADOUT;
    m[n].u.loadout.count = 2;
    m[n].u.loadout.attack_id[0] = 4;
    m[n].u.loadout.attack_id[1] = 4;
    n++;
    m[n].type = PROTO_INPUT;
    m[n].request_id = 0;
    m[n].u.input.tick = 600;
    m[n].u.input.count = PROTO_INPUT_HISTORY;
    for (int i = 0; i < PROTO_INPUT_HISTORY; i++)
        m[n].u.input.input[i] =
            (uint8_t)((PROTO_IN_SLOT1 << (i % 4)) | (i & 1 ? PROTO_IN_GUARD : 0) |
                      (i == 7 ? PROTO_IN_FORWARD | PROTO_IN_BACK : 0));
    n++;
    if (n > max)
        n = max;
    memcpy(out, m, (size_t)n * sizeof *m);
    return n;
}
