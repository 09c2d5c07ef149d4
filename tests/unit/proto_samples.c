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
    static ProtoMsg m[PROTO_SAMPLES_MAX];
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
    for (int i = 0; i < PROTO_KX_BYTES; i++)
        m[n].u.hello_ok.kx_public[i] = (uint8_t)(0x5E + i);
    m[n].u.hello_ok.ciphers = PROTO_CIPHER_CHACHA20_POLY1305 | PROTO_CIPHER_AES256_GCM;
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
    for (int i = 0; i < PROTO_KX_BYTES; i++)
        m[n].u.auth.kx_public[i] = (uint8_t)(i * 5 + 2);
    m[n].u.auth.cipher = PROTO_CIPHER_AES256_GCM;
    for (int i = 0; i < PROTO_SIG_BYTES; i++)
        m[n].u.auth.signature[i] = (uint8_t)(i * 3);
    n++;
    m[n].type = PROTO_REGISTER_OK;
    m[n].u.player.player_id = 42;
    m[n].u.player.created = 1;
    n++;
    m[n].type = PROTO_LOGIN;
    memset(m[n].u.auth.name, 'a', PROTO_MAX_NAME); /* a full-length name */
    memset(m[n].u.auth.kx_public, 0xC1, PROTO_KX_BYTES);
    m[n].u.auth.cipher = PROTO_CIPHER_CHACHA20_POLY1305;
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
    m[n].u.input.match_id = 77;
    m[n].u.input.tick = 600;
    m[n].u.input.count = PROTO_INPUT_HISTORY;
    for (int i = 0; i < PROTO_INPUT_HISTORY; i++)
        m[n].u.input.input[i] =
            (uint8_t)((PROTO_IN_SLOT1 << (i % 4)) | (i & 1 ? PROTO_IN_GUARD : 0) |
                      (i == 7 ? PROTO_IN_FORWARD | PROTO_IN_BACK : 0));
    n++;
    m[n].type = PROTO_QUEUE;
    m[n].u.queue.mode = PROTO_QUEUE_BOT;
    memset(m[n].u.queue.bot, 'b', PROTO_MAX_BOT); /* a full-length name */
    m[n].u.queue.rounds_to_win = 1;
    m[n].u.queue.round_seconds = 99;
    m[n].u.queue.loadout.count = 3;
    for (int i = 0; i < 3; i++)
        m[n].u.queue.loadout.attack_id[i] = (uint64_t)(7 - i);
    n++;
    m[n].type = PROTO_QUEUE; /* against a player, the stored loadout, the default rules */
    n++;
    m[n].type = PROTO_MATCH_START;
    m[n].request_id = 0;
    {
        ProtoMatchStart *st = &m[n].u.start;
        st->match_id = 0x7FFFFFFFFFFFFFFFull;
        st->side = 1;
        snprintf(st->name[0], sizeof st->name[0], "alice");
        memset(st->name[1], 'z', PROTO_MAX_FIGHTER);
        st->sim_version = RULES_SIM_VERSION;
        st->rig_digest = 0x4F3A76A9F6600ABEull;
        st->setup_digest = 0x8000000000000001ull;
        st->options.rounds_to_win = 2;
        st->options.round_ticks = 3600;
        st->options.health = 100;
        st->options.seed = ~0ull;
        st->input_delay = 3;
        st->lead_ticks = 30;
        st->tick = 0;
        st->loadout_count[0] = PROTO_LOADOUT_MAX;
        st->loadout_count[1] = 1;
        for (int i = 0; i < PROTO_LOADOUT_MAX; i++)
            sample_attack(&st->loadout[0][i], i == 0 ? "Overhead Cleave" : "Thrust");
        sample_attack(&st->loadout[1][0], "Rising Cut");
    }
    n++;
    m[n].type = PROTO_SNAPSHOT;
    m[n].request_id = 0;
    m[n].u.snapshot.match_id = 12;
    m[n].u.snapshot.tick = 1234;
    m[n].u.snapshot.hash = 0xFEDCBA9876543210ull;
    m[n].u.snapshot.input_next[0] = 1237;
    m[n].u.snapshot.input_next[1] = 0;
    for (size_t i = 0; i < PROTO_STATE_BYTES; i++)
        m[n].u.snapshot.state[i] = (uint8_t)(i * 7);
    n++;
    m[n].type = PROTO_MATCH_END;
    m[n].request_id = 0;
    m[n].u.end.match_id = 12;
    m[n].u.end.result.winner = -1;
    m[n].u.end.result.outcome = PROTO_OUTCOME_FORFEIT;
    m[n].u.end.result.reason = PROTO_END_FORFEIT;
    m[n].u.end.result.rounds_won[0] = 1;
    m[n].u.end.result.rounds_won[1] = 2;
    m[n].u.end.ticks = 5000;
    m[n].u.end.final_hash = 0x0123456789ABCDEFull;
    m[n].u.end.worst_late_us = 16667;
    m[n].u.end.repeated[0] = 3;
    m[n].u.end.late[1] = 4;
    m[n].u.end.stored = 1;
    snprintf(m[n].u.end.text, sizeof m[n].u.end.text, "bob left: alice wins by forfeit");
    n++;
    m[n].type = PROTO_REPLAY_GET;
    m[n].u.replay_get.match_id = 12;
    m[n].u.replay_get.offset = PROTO_REPLAY_CHUNK;
    n++;
    m[n].type = PROTO_REPLAY;
    m[n].u.replay.match_id = 12;
    m[n].u.replay.total = 2 * PROTO_REPLAY_CHUNK + 5;
    m[n].u.replay.offset = PROTO_REPLAY_CHUNK;
    m[n].u.replay.count = PROTO_REPLAY_CHUNK; /* a full chunk */
    for (int i = 0; i < PROTO_REPLAY_CHUNK; i++)
        m[n].u.replay.bytes[i] = (uint8_t)(i ^ 0x5A);
    n++;
    m[n].type = PROTO_MATCH_LIST;
    m[n].u.match_list.which = PROTO_MATCHES_MINE;
    m[n].u.match_list.before_id = 100;
    m[n].u.match_list.limit = PROTO_MATCH_LIST_MAX;
    n++;
    m[n].type = PROTO_MATCH_LIST_OK;
    m[n].u.match_list_ok.next_before = 90;
    m[n].u.match_list_ok.count = PROTO_MATCH_LIST_MAX;
    for (int i = 0; i < PROTO_MATCH_LIST_MAX; i++) {
        ProtoMatchInfo *mi = &m[n].u.match_list_ok.entry[i];
        mi->match_id = (uint64_t)(121 - i);
        mi->live = (uint8_t)(i == 0);
        snprintf(mi->name[0], sizeof mi->name[0], "player %d", i);
        snprintf(mi->name[1], sizeof mi->name[1], "bot:counter");
        mi->result.winner = (int8_t)(i % 3 - 1);
        mi->result.outcome = (uint8_t)(i % 3);
        mi->result.reason = (uint8_t)(i % 4);
        mi->result.rounds_won[0] = 2;
        mi->started_at = UINT64_C(1767225600) + (unsigned)i;
        mi->ticks = (uint32_t)(600 * i);
        mi->final_hash = UINT64_C(0x9E3779B97F4A7C15) * (unsigned)(i + 1);
        mi->spectators = (uint16_t)(i == 0 ? 3 : 0);
    }
    n++;
    m[n].type = PROTO_WATCH;
    m[n].u.watch.id = 121;
    n++;
    m[n].type = PROTO_LEAVE;
    n++;
    m[n].type = PROTO_ERROR;
    m[n].u.error.code = PROTO_E_BUSY;
    m[n].u.error.request_type = PROTO_ATTACK_SAVE;
    snprintf(m[n].u.error.text, sizeof m[n].u.error.text, "the server's storage is behind");
    n++;
    if (n > max)
        n = max;
    memcpy(out, m, (size_t)n * sizeof *m);
    return n;
}
