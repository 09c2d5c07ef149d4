/* hud_check: what the fight HUD drew, against its state (see hud_check.h).
 * The expected lines are built here from the state's fields, in the words
 * the HUD is meant to use; a panel that says anything else fails the test
 * with both lines. */
#include "hud_check.h"

#include "test_util.h"
#include "ui/ui.h"

void hud_keep(void)
{
    ui_keep_text(1);
}

const char *hud_line(const char *panel, const char *prefix)
{
    const char *l;
    for (int n = 0; (l = ui_drawn(panel, n)); n++)
        if (strncmp(l, prefix, strlen(prefix)) == 0)
            return l;
    return NULL;
}

/* The index of the line of panel equal to text, or -1. */
static int hud_index(const char *panel, const char *text)
{
    const char *l;
    for (int n = 0; (l = ui_drawn(panel, n)); n++)
        if (strcmp(l, text) == 0)
            return n;
    return -1;
}

static void hud_expect(const char *panel, int n, const char *want)
{
    const char *got = ui_drawn(panel, n);
    if (!got || strcmp(got, want) != 0)
        fail_msg("%s, line %d: \"%s\", expected \"%s\"", panel, n, got ? got : "(none)", want);
}

static int hud_count(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, what)); p += strlen(what))
        n++;
    return n;
}

/* A fighter's state and frame as the HUD words it: "startup 12/24". */
static void hud_frame_words(const MatchSetup *s, const Fighter *fi, int f, char *out, size_t cap)
{
    FmFrame fr;
    fm_frame_of(s, fi, f, &fr);
    if (fr.frames)
        snprintf(out, cap, "%s %d/%d", match_state_name(fi->state), fr.frame, fr.frames);
    else if (fi->state == FIGHTER_GUARD)
        snprintf(out, cap, "guard (%s)", fi->guard_up ? "up" : "raising");
    else
        snprintf(out, cap, "%s", match_state_name(fi->state));
}

static void hud_health(const Fm *fm, int f, HudSeen *seen)
{
    const MatchSetup *s = fm_room_source(fm)->setup;
    const Fighter *fi = &fm_room_shown(fm)->state.fighter[f];
    char panel[32], want[64];
    snprintf(panel, sizeof panel, "##health%d", f);
    const char *head = ui_drawn(panel, 0);
    if (!head)
        fail_msg("%s was not drawn", panel);
    if (!strstr(head, fm_room_source(fm)->name[f]))
        fail_msg("%s: \"%s\" does not name \"%s\"", panel, head, fm_room_source(fm)->name[f]);
    int pips = s->options.rounds_to_win < 3 ? s->options.rounds_to_win : 3;
    int won = fi->rounds_won < pips ? fi->rounds_won : pips;
    seen->rounds_won[f] = hud_count(head, "(*)");
    if (seen->rounds_won[f] != won || hud_count(head, "( )") != pips - won)
        fail_msg("%s: \"%s\", with %d of %d rounds won", panel, head, fi->rounds_won, pips);
    snprintf(want, sizeof want, "%d / %d", fi->health, s->options.health);
    hud_expect(panel, 1, want);
    seen->health[f] = atoi(ui_drawn(panel, 1));
}

static void hud_clock(const Fm *fm, HudSeen *seen)
{
    const MatchState *st = &fm_room_shown(fm)->state;
    char want[32];
    seen->clock = -1;
    if (st->phase == MATCH_FIGHT) {
        int left = fm_room_source(fm)->setup->options.round_ticks - (int)st->phase_tick;
        seen->clock = left <= 0 ? 0 : (left + RULES_TICK_HZ - 1) / RULES_TICK_HZ;
        snprintf(want, sizeof want, "%d", seen->clock);
    } else {
        snprintf(want, sizeof want, "--");
    }
    hud_expect("##clock", 0, want);
    snprintf(want, sizeof want, "round %d", st->round + 1);
    hud_expect("##clock", 1, want);
    seen->round = st->round + 1;
}

static void hud_attack(const Fm *fm, HudSeen *seen)
{
    const char *panel = "Attack##hud";
    const MatchSetup *s = fm_room_source(fm)->setup;
    int me = fm_me(fm);
    const Fighter *fi = &fm_room_shown(fm)->fighter[me].fighter;
    FmFrame fr;
    fm_frame_of(s, fi, me, &fr);
    char want[96];
    hud_frame_words(s, fi, me, want, sizeof want);
    hud_expect(panel, 1, want);
    if (fr.slot >= 0) {
        hud_expect(panel, 0, s->attack[me][fr.slot].attack.name);
        seen->chain_link = fr.chain + 1;
        seen->chain_pct = 100 - fr.chain * RULES_CHAIN_DAMAGE_STEP_PCT;
        snprintf(want, sizeof want, "chain: link %d of %d, %d%% damage", seen->chain_link,
                 RULES_CHAIN_MAX, seen->chain_pct);
    } else {
        hud_expect(panel, 0, "no attack");
        seen->chain_link = 0;
        seen->chain_pct = 0;
        snprintf(want, sizeof want, "chain: none");
    }
    const char *chain = hud_line(panel, "chain: ");
    if (!chain || strcmp(chain, want) != 0)
        fail_msg("%s: \"%s\", expected \"%s\"", panel, chain ? chain : "(none)", want);
}

static void hud_corner(const Fm *fm, HudSeen *seen)
{
    FmLink link;
    fm_room_source(fm)->ops->link(fm_room_source(fm), &link);
    char want[64];
    seen->online = link.online;
    if (link.online)
        snprintf(want, sizeof want, "ping %.0f ms  loss %.1f%%", (double)link.ping_ms,
                 (double)link.loss_pct);
    else
        snprintf(want, sizeof want, "offline");
    hud_expect("##corner", 0, want);
    seen->ping_ms = seen->loss_pct = -1.0;
    if (link.online && sscanf(ui_drawn("##corner", 0), "ping %lf ms  loss %lf%%", &seen->ping_ms,
                              &seen->loss_pct) != 2)
        fail_msg("##corner: \"%s\" has no figures", ui_drawn("##corner", 0));
}

static void hud_frames(const Fm *fm, HudSeen *seen)
{
    const char *panel = "Frame data##frames";
    const MatchState *st = &fm_room_shown(fm)->state;
    seen->frames_open = ui_drawn(panel, 0) != NULL;
    seen->hit_kind = 0;
    if (seen->frames_open != (fm_room_frames_panel(fm) != 0))
        fail_msg("the frame data panel is %s, but the room has it %s",
                 seen->frames_open ? "drawn" : "not drawn",
                 fm_room_frames_panel(fm) ? "open" : "closed");
    if (!seen->frames_open)
        return;
    char want[256];
    snprintf(want, sizeof want, "tick %u   distance %.3f m", (unsigned)st->tick,
             (double)match_distance_mm(st) * 0.001);
    hud_expect(panel, 0, want);
    for (int f = 0; f < MATCH_FIGHTERS; f++) {
        int at = hud_index(panel, fm_room_source(fm)->name[f]);
        if (at < 0)
            fail_msg("%s has no heading \"%s\"", panel, fm_room_source(fm)->name[f]);
        hud_frame_words(fm_room_source(fm)->setup, &fm_room_shown(fm)->fighter[f].fighter, f, want,
                        sizeof want);
        hud_expect(panel, at + 1, want);
    }
    int at = hud_index(panel, "last hit");
    const MatchEvent *ev = &fm_room_last_hit(fm)->ev;
    if (!ev->kind) {
        if (at >= 0 || hud_index(panel, "no hit yet") < 0)
            fail_msg("%s: no hit yet, and it does not say so", panel);
        return;
    }
    if (at < 0)
        fail_msg("%s: a hit at tick %u, and no \"last hit\"", panel,
                 (unsigned)fm_room_last_hit(fm)->tick);
    snprintf(want, sizeof want, "%s %s the %s at tick %u: %d damage at %.1f m/s (link %d, %d%%)",
             fm_room_source(fm)->name[ev->fighter],
             ev->kind == MATCH_EV_HIT ? "hit" : "was guarded on", rig_hurt_name(ev->zone),
             (unsigned)fm_room_last_hit(fm)->tick, ev->damage, (double)ev->speed_mps, ev->chain + 1,
             100 - ev->chain * RULES_CHAIN_DAMAGE_STEP_PCT);
    hud_expect(panel, at + 1, want);
    const char *words = strstr(ui_drawn(panel, at + 1), " at tick ");
    if (!words || sscanf(words, " at tick %u: %d damage", &seen->hit_tick, &seen->hit_damage) != 2)
        fail_msg("%s: the last hit has no tick and damage", panel);
    seen->hit_kind = ev->kind;
    seen->hit_by = ev->fighter;
}

void hud_check(const Fm *fm, HudSeen *seen)
{
    memset(seen, 0, sizeof *seen);
    for (int f = 0; f < MATCH_FIGHTERS; f++)
        hud_health(fm, f, seen);
    hud_clock(fm, seen);
    hud_attack(fm, seen);
    hud_corner(fm, seen);
    hud_frames(fm, seen);
}

void hud_tally(HudTally *ty, const Fm *fm, HudSeen *seen)
{
    hud_check(fm, seen);
    if (ty->frames++ && seen->round == ty->round_last && seen->clock >= 0 && ty->clock_last >= 0) {
        ty->clock_down += seen->clock < ty->clock_last;
        ty->clock_up += seen->clock > ty->clock_last;
    }
    ty->clock_last = seen->clock;
    ty->round_last = seen->round;
    if (fm_room_shown(fm)->state.phase != MATCH_OVER &&
        seen->rounds_won[0] + seen->rounds_won[1] > 0)
        ty->pips_in_play++;
    if (seen->chain_link >= 2 &&
        seen->chain_pct == 100 - (seen->chain_link - 1) * RULES_CHAIN_DAMAGE_STEP_PCT)
        ty->chain_seen++;
    ty->ping_shown += seen->online && seen->ping_ms > 0.0;
    ty->loss_shown += seen->online && seen->loss_pct > 0.0;
    ty->frames_open += seen->frames_open;
    ty->frames_shut += !seen->frames_open;
}

void hud_tally_print(const HudTally *ty)
{
    printf("the HUD: %d frames; the clock down %d times, up %d; a round won shown in play in %d; "
           "a chain link in %d; ping in %d, loss in %d; the frame data shut in %d, open in %d\n",
           ty->frames, ty->clock_down, ty->clock_up, ty->pips_in_play, ty->chain_seen,
           ty->ping_shown, ty->loss_shown, ty->frames_shut, ty->frames_open);
}
