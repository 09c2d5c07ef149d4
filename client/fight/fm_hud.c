/* fm_hud: the fight room's HUD and panels (see fm_hud.h). Everything here
 * reads the state the room shows this frame (fm->show); what its buttons ask
 * of the room it returns (FmHudWants) for fm_fight to do, so the buttons,
 * the keys and the tests act alike. Widget labels are what the UI tests click
 * (ui_rect). */
#include "fight/fm_hud.h"

#include "ui/theme.h"
#include "ui/ui.h"

#include <stdio.h>
#include <string.h>

#define FM_MARGIN 8.0f
#define FM_SIDE_W 300.0f
#define FM_HEALTH_W 290.0f
#define FM_FRAMES_W 370.0f
#define FM_WIDE_W 1000.0f /* narrower windows leave out the corner and the chain panel */

/* "you", "the bot" from a side's name. */
static const char *fm_name(const Fm *fm, int f)
{
    return fm->src->name[f];
}

static int fm_left(const Fm *fm)
{
    return fm_me(fm);
}

/* ---- The top: health, the clock, the rounds ---- */

static void fm_hud_health(Fm *fm, int f, float x, float y, float width, int right)
{
    const MatchState *st = &fm->show.state;
    const Fighter *fi = &st->fighter[f];
    const MatchSetup *s = fm->src->setup;
    char label[32];
    snprintf(label, sizeof label, "##health%d", f);
    if (ui_begin(label, x, y, width, 0.0f,
                 UI_WIN_FIXED | UI_WIN_NO_TITLE | UI_WIN_TRANSPARENT | UI_WIN_NO_INPUT |
                     UI_WIN_AUTOSIZE)) {
        char pips[16] = "";
        for (int r = 0; r < s->options.rounds_to_win && r < 3; r++)
            strcat(pips, r < fi->rounds_won ? "(*) " : "( ) ");
        if (right) {
            ui_text("%s   %s", pips, fm_name(fm, f));
        } else {
            ui_text("%s   %s", fm_name(fm, f), pips);
        }
        float frac = s->options.health > 0 ? (float)fi->health / (float)s->options.health : 0.0f;
        char text[32];
        snprintf(text, sizeof text, "%d / %d", fi->health, s->options.health);
        ThemeColor c = theme_health(frac);
        ui_bar(frac, -1.0f, 18.0f, c.r, c.g, c.b, text);
    }
    ui_end();
}

static void fm_hud_clock(Fm *fm, float cx, float y)
{
    const MatchState *st = &fm->show.state;
    const MatchSetup *s = fm->src->setup;
    if (ui_begin("##clock", cx - 55.0f, y, 110.0f, 0.0f,
                 UI_WIN_FIXED | UI_WIN_NO_TITLE | UI_WIN_TRANSPARENT | UI_WIN_NO_INPUT |
                     UI_WIN_AUTOSIZE)) {
        char clock[16];
        if (st->phase == MATCH_FIGHT) {
            int left_ticks = s->options.round_ticks - st->phase_tick;
            if (left_ticks < 0)
                left_ticks = 0;
            snprintf(clock, sizeof clock, "%d", (left_ticks + RULES_TICK_HZ - 1) / RULES_TICK_HZ);
        } else {
            snprintf(clock, sizeof clock, "--"); /* between rounds, and over */
        }
        ui_text_big(2.0f, THEME_RGB(THEME_CLOCK), clock);
        ui_text("round %d", st->round + 1);
    }
    ui_end();
}

/* ---- The player's attack and frame, the chain ---- */

static void fm_hud_frame_line(const Fm *fm, int f, char *out, size_t size)
{
    const Fighter *fi = &fm->show.fighter[f].fighter;
    FmFrame fr;
    fm_frame_of(fm->src->setup, fi, f, &fr);
    const char *state = match_state_name(fi->state);
    if (fr.frames)
        snprintf(out, size, "%s %d/%d", state, fr.frame, fr.frames);
    else if (fi->state == FIGHTER_GUARD)
        snprintf(out, size, "guard%s", fi->guard_up ? " (up)" : " (raising)");
    else
        snprintf(out, size, "%s", state);
}

static void fm_hud_attack(Fm *fm, float x, float y, float w)
{
    int me = fm_left(fm);
    const MatchSetup *s = fm->src->setup;
    const Fighter *fi = &fm->show.fighter[me].fighter;
    FmFrame fr;
    fm_frame_of(s, fi, me, &fr);
    if (ui_begin("Attack##hud", x, y, w, 0.0f,
                 UI_WIN_FIXED | UI_WIN_TRANSPARENT | UI_WIN_NO_INPUT | UI_WIN_AUTOSIZE)) {
        char line[64];
        fm_hud_frame_line(fm, me, line, sizeof line);
        if (fr.slot >= 0) {
            ui_heading(s->attack[me][fr.slot].attack.name);
            int startup =
                fi->state == FIGHTER_STARTUP ? fi->state_ticks : fm->startup_seen[me][fr.slot];
            ui_text("%s", line);
            ui_text("startup %d  active %d  recovery %d", startup, fr.active_ticks,
                    fr.recovery_ticks);
            float len[3] = {(float)startup, (float)fr.active_ticks, (float)fr.recovery_ticks};
            float before = fi->state == FIGHTER_ACTIVE
                               ? len[0]
                               : (fi->state == FIGHTER_RECOVERY ? len[0] + len[1] : 0.0f);
            float total = len[0] + len[1] + len[2];
            float mark = total > 0.0f ? (before + (float)fi->state_tick) / total : -1.0f;
            const float rgb[3][3] = {{THEME_RGB(THEME_PHASE_STARTUP)},
                                     {THEME_RGB(THEME_PHASE_ACTIVE)},
                                     {THEME_RGB(THEME_PHASE_RECOVERY)}};
            ui_segments(len, rgb, 3, 0.0f, 10.0f, mark);
            ui_text("chain: link %d of %d, %d%% damage", fi->chain + 1, RULES_CHAIN_MAX,
                    fm_chain_damage_pct(fi->chain));
        } else {
            ui_heading("no attack");
            ui_text("%s", line);
            ui_text_color(THEME_RGB(THEME_DIM), "chain: none");
        }
    }
    ui_end();
}

static void fm_hud_chain(Fm *fm, float x, float y, float w)
{
    int me = fm_left(fm);
    const MatchSetup *s = fm->src->setup;
    FmChainOption opt[MATCH_LOADOUT_MAX];
    fm_chain_options(s, &fm->show.state, me, opt);
    if (ui_begin("What a press does now##chain", x, y, w, 0.0f,
                 UI_WIN_FIXED | UI_WIN_TRANSPARENT | UI_WIN_NO_INPUT | UI_WIN_AUTOSIZE)) {
        for (int slot = 0; slot < MATCH_LOADOUT_MAX; slot++) {
            const FmChainOption *o = &opt[slot];
            char keys[64];
            fm_keys_describe(&fm->keys, FM_ACT_ATTACK1 + slot, keys, sizeof keys);
            if (o->kind == FM_CHAIN_EMPTY) {
                ui_text_color(THEME_RGB(THEME_EMPTY), "%d  (empty slot)", slot + 1);
                continue;
            }
            const char *name = s->attack[me][slot].attack.name;
            char what[96];
            ThemeId color = THEME_HINT;
            switch (o->kind) {
            case FM_CHAIN_FRESH:
                snprintf(what, sizeof what, "starts: out in %d", o->startup_ticks);
                color = THEME_CHAIN_FRESH;
                break;
            case FM_CHAIN_NOW:
                snprintf(what, sizeof what, "CHAINS NOW: link %d, out in %d, %d%%", o->link + 1,
                         o->startup_ticks, o->damage_pct);
                color = THEME_CHAIN_NOW;
                break;
            case FM_CHAIN_QUEUED:
                snprintf(what, sizeof what, "queued: link %d, out in %d, %d%%", o->link + 1,
                         o->startup_ticks, o->damage_pct);
                color = THEME_CHAIN_QUEUED;
                break;
            case FM_CHAIN_SOON:
                snprintf(what, sizeof what, "chains in %d ticks", o->in_ticks);
                color = THEME_CHAIN_SOON;
                break;
            default: snprintf(what, sizeof what, "not now"); break;
            }
            ui_text_color(THEME_RGB(color), "%d  %s: %s", slot + 1, name, what);
            ui_same_line();
            ui_text_color(THEME_RGB(THEME_KEYS), "(%s)", keys);
        }
    }
    ui_end();
}

/* ---- The corner: the link, the match, the keys ---- */

static void fm_hud_corner(Fm *fm)
{
    FmLink link;
    fm->src->ops->link(fm->src, &link);
    if (ui_begin("##corner", FM_MARGIN, FM_MARGIN, 260.0f, 0.0f,
                 UI_WIN_FIXED | UI_WIN_NO_TITLE | UI_WIN_TRANSPARENT | UI_WIN_NO_INPUT |
                     UI_WIN_AUTOSIZE)) {
        if (link.online)
            ui_text("ping %.0f ms  loss %.1f%%", (double)link.ping_ms, (double)link.loss_pct);
        else
            ui_text_color(THEME_RGB(THEME_DIM), "offline");
        if (fm->replay)
            ui_text("replay: %s", fm->replay->name);
        else if (fm->src->match_id[0])
            ui_text("match %s", fm->src->match_id);
        else
            ui_text("%s: %s", fm->src->ops->kind, fm->src->name[1 - fm_me(fm)]);
        char hit[32], fr[32], cam[32], menu[32];
        fm_keys_describe(&fm->keys, FM_ACT_HITBOXES, hit, sizeof hit);
        fm_keys_describe(&fm->keys, FM_ACT_FRAMES, fr, sizeof fr);
        fm_keys_describe(&fm->keys, FM_ACT_CAMERA, cam, sizeof cam);
        fm_keys_describe(&fm->keys, FM_ACT_MENU, menu, sizeof menu);
        ui_text_color(THEME_RGB(THEME_NOTE), "%s menu  %s hitboxes%s", menu, hit,
                      fm->hitboxes ? " (on)" : "");
        ui_text_color(THEME_RGB(THEME_NOTE), "%s frame data  %s camera", fr, cam);
        if (fm->latency.count)
            ui_text_color(THEME_RGB(THEME_NOTE), "press to screen %.0f ms", fm->latency.last_ms);
    }
    ui_end();
}

/* ---- Training: both fighters' frame data, the last hit, the log ---- */

static void fm_hud_frames(Fm *fm, float w, float h, float bottom)
{
    const MatchSetup *s = fm->src->setup;
    const MatchState *st = &fm->show.state;
    float fw = FM_FRAMES_W < w * 0.45f ? FM_FRAMES_W : w * 0.45f;
    float fh = h * 0.55f < bottom - 80.0f - FM_MARGIN ? h * 0.55f : bottom - 80.0f - FM_MARGIN;
    if (ui_begin("Frame data##frames", w - fw - FM_MARGIN, 80.0f, fw, fh,
                 UI_WIN_FIXED | UI_WIN_TRANSPARENT | UI_WIN_NO_INPUT)) {
        ui_text("tick %u   distance %.3f m", (unsigned)st->tick,
                (double)match_distance_mm(st) * 0.001);
        for (int k = 0; k < MATCH_FIGHTERS; k++) {
            int f = k == 0 ? fm_left(fm) : 1 - fm_left(fm);
            const Fighter *fi = &fm->show.fighter[f].fighter;
            char line[64];
            fm_hud_frame_line(fm, f, line, sizeof line);
            ui_separator();
            ui_heading(fm_name(fm, f));
            ui_text("%s", line);
            if (fi->slot >= 0 && fi->slot < s->loadout_count[f])
                ui_text("%s, link %d", s->attack[f][fi->slot].attack.name, fi->chain + 1);
            ui_text("attacks %d  hits %d  damage %d  parries %d", fi->attacks, fi->hits, fi->damage,
                    fi->parries);
        }
        ui_separator();
        const MatchEvent *ev = &fm->last_hit.ev;
        if (ev->kind) {
            ui_heading("last hit");
            ui_text_wrapped("%s %s the %s at tick %u: %d damage at %.1f m/s (link %d, %d%%)",
                            fm_name(fm, ev->fighter),
                            ev->kind == MATCH_EV_HIT ? "hit" : "was guarded on",
                            rig_hurt_name(ev->zone), (unsigned)fm->last_hit.tick, ev->damage,
                            (double)ev->speed_mps, ev->chain + 1, fm_chain_damage_pct(ev->chain));
        } else {
            ui_text_color(THEME_RGB(THEME_DIM), "no hit yet");
        }
        ui_separator();
        for (int i = fm->log_count - 1; i >= 0; i--) {
            const FmLogLine *l = &fm->log[i];
            ThemeId c = l->fighter == fm_left(fm) ? THEME_LOG_MINE
                        : l->fighter < 0          ? THEME_LOG_MATCH
                                                  : THEME_LOG_OTHER;
            ui_text_color(THEME_RGB(c), "%5u %s", (unsigned)l->tick, l->text);
        }
    }
    ui_end();
}

/* ---- Banners: a round starting, a round won ---- */

static void fm_banner(float w, float h, const char *text, const char *small)
{
    if (ui_begin("##banner", w * 0.5f - 200.0f, h * 0.30f, 400.0f, 0.0f,
                 UI_WIN_FIXED | UI_WIN_NO_TITLE | UI_WIN_TRANSPARENT | UI_WIN_NO_INPUT |
                     UI_WIN_AUTOSIZE)) {
        ui_text_big(2.4f, THEME_RGB(THEME_BANNER), text);
        if (small)
            ui_text("%s", small);
    }
    ui_end();
}

static void fm_hud_banners(Fm *fm, float w, float h)
{
    const MatchState *st = &fm->show.state;
    char text[64], small[96];
    if (fm->menu_open && fm->local) {
        fm_banner(w, h, "Paused", NULL);
    } else if (st->phase == MATCH_OVER && fm->replay) {
        if (st->winner < 0)
            snprintf(text, sizeof text, "A draw");
        else
            snprintf(text, sizeof text, "%s wins", fm_name(fm, st->winner));
        snprintf(small, sizeof small, "%d - %d in rounds", st->fighter[0].rounds_won,
                 st->fighter[1].rounds_won);
        fm_banner(w, h, text, small);
    } else if (st->phase == MATCH_FIGHT && st->phase_tick < RULES_TICK_HZ) {
        snprintf(text, sizeof text, "Round %d", st->round + 1);
        fm_banner(w, h, text, st->phase_tick < RULES_TICK_HZ / 2 ? NULL : "Fight!");
    } else if (st->phase == MATCH_BREAK && st->round_count > 0) {
        const MatchRound *r = &st->rounds[st->round_count - 1];
        snprintf(text, sizeof text, "%s", r->reason == MATCH_END_KO ? "KO" : "Time");
        if (r->winner < 0)
            snprintf(small, sizeof small, "round %d is a draw", st->round_count);
        else
            snprintf(small, sizeof small, "round %d to %s", st->round_count,
                     fm_name(fm, r->winner));
        fm_banner(w, h, text, small);
    }
}

/* ---- Saving a practice match's replay ---- */

static void fm_save_row(Fm *fm, const char *tag, FmHudWants *want)
{
    char field[40], button[40];
    snprintf(field, sizeof field, "##replay_path%s", tag);
    snprintf(button, sizeof button, "Save replay%s", tag);
    ui_next_width(230.0f);
    ui_input_text(field, fm->save_path, sizeof fm->save_path);
    ui_same_line();
    if (ui_button(button))
        want->save_replay = 1;
}

/* A spectator has no rematch to ask for: the players choose. */
static int fm_can_rematch(const Fm *fm)
{
    return fm->src->ops->rematch && !(fm->net && fm->net->desc.watch > 0);
}

static void fm_leave_buttons(const Fm *fm, const char *tag, FmHudWants *want)
{
    char label[48];
    if (fm->desc.from_editor) {
        snprintf(label, sizeof label, "Back to the editor%s", tag);
        if (ui_button(label))
            want->exit = FM_BACK;
    } else {
        snprintf(label, sizeof label, "Quit%s", tag);
        if (ui_button(label))
            want->exit = FM_QUIT;
    }
}

/* ---- The menu (practice: paused) ---- */

static void fm_hud_menu(Fm *fm, float w, float h, FmHudWants *want)
{
    float mw = 460.0f;
    if (ui_begin("Menu##menu", (w - mw) * 0.5f, h * 0.40f, mw, 0.0f,
                 UI_WIN_FIXED | UI_WIN_AUTOSIZE)) {
        char menu[32];
        fm_keys_describe(&fm->keys, FM_ACT_MENU, menu, sizeof menu);
        if (fm->local)
            ui_text("The match is paused. %s resumes.", menu);
        else if (fm->net && fm->net->state == FM_NET_LIVE)
            ui_text("The match goes on while this is open (%s closes it); %s.", menu,
                    fm->src->me < 0 ? "leaving stops watching" : "leaving concedes");
        if (ui_button("Resume##menu"))
            want->resume = 1;
        if (fm_can_rematch(fm)) {
            ui_same_line();
            if (ui_button("Rematch##menu"))
                want->rematch = 1;
        }
        ui_same_line();
        fm_leave_buttons(fm, "##menu", want);
        if (fm->local) {
            ui_separator();
            ui_text("The replay so far:");
            fm_save_row(fm, "##menu", want);
        }
        ui_separator();
        ui_heading("Keys");
        for (int a = 0; a < FM_ACTIONS; a++) {
            char keys[64];
            fm_keys_describe(&fm->keys, a, keys, sizeof keys);
            ui_text("%-11s %s", fm_action_name(a), keys);
        }
        ui_text_color(THEME_RGB(THEME_NOTE), "%s",
                      fm->keys.path[0] ? fm->keys.path
                                       : "the defaults (keys.conf in the config folder "
                                         "changes them: docs/fighting.md, \"Keys\")");
    }
    ui_end();
}

/* ---- The end of a match ---- */

static void fm_hud_end(Fm *fm, float w, float h, FmHudWants *want)
{
    const MatchState *st = &fm->show.state;
    int me = fm_me(fm);
    float ew = 480.0f;
    if (ui_begin("The match is over##end", (w - ew) * 0.5f, h * 0.24f, ew, 0.0f,
                 UI_WIN_FIXED | UI_WIN_AUTOSIZE)) {
        char head[96];
        int mine = st->fighter[me].rounds_won, theirs = st->fighter[1 - me].rounds_won;
        if (st->winner < 0)
            snprintf(head, sizeof head, "A draw, %d - %d", mine, theirs);
        else if (fm->src->me < 0) /* watching: neither side is "you" */
            snprintf(head, sizeof head, "%s wins, %d - %d", fm_name(fm, st->winner),
                     st->fighter[st->winner].rounds_won, st->fighter[1 - st->winner].rounds_won);
        else if (st->winner == me)
            snprintf(head, sizeof head, "You win, %d - %d", mine, theirs);
        else
            snprintf(head, sizeof head, "%s wins, %d - %d", fm_name(fm, st->winner), theirs, mine);
        ui_text_big(1.8f, THEME_RGB(THEME_BANNER), head);
        for (int r = 0; r < st->round_count; r++) {
            const MatchRound *mr = &st->rounds[r];
            ui_text("round %d: %s by %s at tick %u, health %d - %d", r + 1,
                    mr->winner < 0 ? "a draw" : fm_name(fm, mr->winner), match_end_name(mr->reason),
                    (unsigned)mr->tick, mr->health[me], mr->health[1 - me]);
        }
        if (fm->net)
            ui_text_wrapped("server: %s", fm->net->end.text);
        if (fm->src->match_id[0])
            ui_text("match id %s%s", fm->src->match_id,
                    fm->net && fm->net->end.stored ? " (stored: replay mode lists it)" : "");
        else
            ui_text_color(THEME_RGB(THEME_DIM), "a local match: no match id, nothing stored");
        ui_text("final hash %016llx", (unsigned long long)match_hash(st));
        if (fm_can_rematch(fm)) {
            if (ui_button("Rematch##end"))
                want->rematch = 1;
            ui_same_line();
        }
        fm_leave_buttons(fm, "##end", want);
        if (fm->local)
            fm_save_row(fm, "##end", want);
    }
    ui_end();
}

/* ---- Replay mode: the transport and the hash check ---- */

static void fm_hud_replay(Fm *fm, float w, float h)
{
    RpReplay *rp = fm->replay;
    float bw = w - 2.0f * FM_MARGIN, bh = 5.6f * ui_line_height();
    if (ui_begin("Replay##replay", FM_MARGIN, h - bh - FM_MARGIN, bw, bh,
                 UI_WIN_FIXED | UI_WIN_NO_TITLE | UI_WIN_TRANSPARENT)) {
        if (ui_button("|<##replay"))
            rp_seek(rp, 0.0);
        ui_same_line();
        if (ui_button("<##replay"))
            rp_step(rp, -1);
        ui_same_line();
        if (ui_button(rp->playing ? "Pause##replay" : "Play##replay"))
            rp_play(rp, !rp->playing);
        ui_same_line();
        if (ui_button(">##replay"))
            rp_step(rp, 1);
        ui_same_line();
        if (ui_button(">|##replay"))
            rp_seek(rp, (double)rp->ticks);
        ui_same_line();
        static const char *const speed[RP_SPEEDS] = {"1/4x##speed", "1/2x##speed", "1x##speed",
                                                     "2x##speed", "4x##speed"};
        for (int i = 0; i < RP_SPEEDS; i++) {
            if (ui_radio(speed[i], rp->speed == i))
                rp->speed = i;
            ui_same_line();
        }
        uint32_t t = rp_tick(rp);
        ui_text("tick %u / %u  (%.2f s)", (unsigned)t, (unsigned)rp->ticks,
                (double)t / RULES_TICK_HZ);
        float pos = (float)rp->pos;
        ui_next_width(-1.0f);
        if (ui_slider("##scrub", &pos, 0.0f, (float)rp->ticks, "") & UI_CHANGED) {
            rp->playing = 0;
            rp_seek(rp, (double)(int)(pos + 0.5f));
        }
        if (rp->check == RP_VERIFIED)
            ui_text_color(THEME_RGB(THEME_VERIFIED), "%s", rp->check_msg);
        else
            ui_text_color(THEME_RGB(THEME_ERROR), "%s", rp->check_msg);
        uint32_t at = 0;
        int agrees = 0;
        if (rp_checkpoint_before(rp, t, &at, &agrees) >= 0)
            ui_text_color(THEME_RGB(agrees ? THEME_HASH : THEME_ERROR),
                          "hash here %016llx; the checkpoint at tick %u %s",
                          (unsigned long long)match_hash(&rp->cur), (unsigned)at,
                          agrees ? "agrees" : "differs");
        else
            ui_text_color(THEME_RGB(THEME_HASH), "hash here %016llx",
                          (unsigned long long)match_hash(&rp->cur));
    }
    ui_end();
}

/* The source's status: waiting for the server, a forfeit, a lost connection. */
static void fm_hud_status(Fm *fm, float w, float h)
{
    const FmSource *src = fm->src;
    if (!src->status[0])
        return;
    float mw = w * 0.6f;
    if (ui_begin("##status", (w - mw) * 0.5f, h * 0.16f, mw, 0.0f,
                 UI_WIN_FIXED | UI_WIN_NO_TITLE | UI_WIN_NO_INPUT | UI_WIN_AUTOSIZE)) {
        if (src->status_error)
            ui_text_color(THEME_RGB(THEME_ERROR), "%s", src->status);
        else
            ui_text_wrapped("%s", src->status);
    }
    ui_end();
}

static void fm_hud_message(Fm *fm, float w, float y)
{
    if (!fm->message[0] || fm->message_age_s > (fm->message_error ? 15.0f : 6.0f))
        return;
    float mw = w * 0.6f;
    if (ui_begin("##message", (w - mw) * 0.5f, y, mw, 0.0f,
                 UI_WIN_FIXED | UI_WIN_NO_TITLE | UI_WIN_TRANSPARENT | UI_WIN_NO_INPUT |
                     UI_WIN_AUTOSIZE)) {
        if (fm->message_error)
            ui_text_color(THEME_RGB(THEME_ERROR), "%s", fm->message);
        else
            ui_text_wrapped("%s", fm->message);
    }
    ui_end();
}

FmHudWants fm_hud(Fm *fm, Win *win)
{
    FmHudWants want;
    memset(&want, 0, sizeof want);
    float w = (float)win->width, h = (float)win->height;
    int left = fm_left(fm), wide = w >= FM_WIDE_W;
    float cx = w * 0.5f, hw = cx - 65.0f - FM_MARGIN;
    if (hw > FM_HEALTH_W)
        hw = FM_HEALTH_W;
    fm_hud_health(fm, left, cx - 65.0f - hw, FM_MARGIN, hw, 0);
    fm_hud_health(fm, 1 - left, cx + 65.0f, FM_MARGIN, hw, 1);
    fm_hud_clock(fm, cx, FM_MARGIN);
    if (wide)
        fm_hud_corner(fm);
    float bottom = fm->replay ? h - 5.6f * ui_line_height() - 2.0f * FM_MARGIN : h - FM_MARGIN;
    if (fm->frames_panel)
        fm_hud_frames(fm, w, h, bottom);
    float panel_h = 6.6f * ui_line_height();
    /* A short window has room for the attack panel only below the top. */
    if (bottom - panel_h > 5.0f * ui_line_height())
        fm_hud_attack(fm, FM_MARGIN, bottom - panel_h,
                      FM_SIDE_W < w * 0.45f ? FM_SIDE_W : w * 0.45f);
    if (fm->src->me >= 0 && wide)
        fm_hud_chain(fm, FM_SIDE_W + 2.0f * FM_MARGIN, bottom - panel_h,
                     w - FM_SIDE_W - 3.0f * FM_MARGIN > 620.0f ? 620.0f
                                                               : w - FM_SIDE_W - 3.0f * FM_MARGIN);
    fm_hud_banners(fm, w, h);
    fm_hud_status(fm, w, h);
    fm_hud_message(fm, w, bottom - panel_h - 2.4f * ui_line_height());
    if (fm->replay)
        fm_hud_replay(fm, w, h);
    if (fm->menu_open)
        fm_hud_menu(fm, w, h, &want);
    else if (fm->show.state.phase == MATCH_OVER && (fm->src->me >= 0 || fm->net))
        fm_hud_end(fm, w, h, &want); /* a player's, or a spectator's of a server match */
    return want;
}
