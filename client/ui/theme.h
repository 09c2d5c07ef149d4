/* theme: every colour the HUD, the editor's panels and the UI's own widgets
 * pick, in one table by name (the 3D scene's colours are the renderer's and
 * the scene's: r_scene.c, ed_scene.c). Components are 0..1, alpha 1 unless
 * said. The ImGui style under it is ImGui's dark one (ui.cpp). */
#ifndef FIGHT_THEME_H
#define FIGHT_THEME_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ThemeColor {
    float r, g, b, a;
} ThemeColor;

typedef enum ThemeId {
    /* Text, by what it says. */
    THEME_HEADING = 0, /* a panel's heading (ui_heading) */
    THEME_ERROR,       /* an error line, a failed check */
    THEME_GOOD,        /* online; a stat that gets better; a chain link that comes sooner */
    THEME_WORSE,       /* a stat that gets worse; a link that comes later */
    THEME_BUSY,        /* a server call in flight */
    THEME_DIM,         /* nothing there yet ("no hit yet", "offline") */
    THEME_NOTE,        /* a hint under a panel, the keys file */
    THEME_HINT,        /* a hint in the Pose panel; a chain press that does nothing now */
    THEME_LIST_HEAD,   /* a heading inside a list ("yours:") */
    THEME_KEYS,        /* the keys beside a HUD line */
    THEME_EMPTY,       /* an empty loadout slot */
    /* The editor. */
    THEME_BONE_SELECTED, /* the selected bone's name in the Pose panel */
    THEME_LIMIT,         /* the "limit" tag */
    THEME_CONTACT,       /* where the swing lands */
    THEME_LABEL_START,   /* the labels over the view: the start key's tip */
    THEME_LABEL_END,     /* the end key's tip */
    THEME_LABEL_HIT,     /* the hit, and a tip out of reach */
    THEME_LABEL_BONE,    /* the selected bone */
    /* The HUD. */
    THEME_CLOCK,          /* the round's clock */
    THEME_BANNER,         /* the banners and the end screen's head line */
    THEME_PHASE_STARTUP,  /* the swing's bar: startup */
    THEME_PHASE_ACTIVE,   /* active */
    THEME_PHASE_RECOVERY, /* recovery */
    THEME_CHAIN_FRESH,    /* what a press does now: starts an attack */
    THEME_CHAIN_NOW,      /* chains now */
    THEME_CHAIN_QUEUED,   /* queued */
    THEME_CHAIN_SOON,     /* chains in a few ticks */
    THEME_LOG_MINE,       /* a log line about the fighter on the left */
    THEME_LOG_OTHER,      /* about the other one */
    THEME_LOG_MATCH,      /* about the match */
    THEME_VERIFIED,       /* the replay's hashes agree */
    THEME_HASH,           /* a hash that agrees with its checkpoint, or has none */
    /* The UI's own widgets (ui.cpp). */
    THEME_PLOT_MARK,         /* the plot's mark (the blend shown) */
    THEME_PLOT_CONTACT,      /* the plot's contact line */
    THEME_LABEL_SHADOW,      /* under a label over the view (alpha 200/255) */
    THEME_SEGMENT_MARKER,    /* the marker over a segmented bar */
    THEME_PANEL_SEE_THROUGH, /* a see-through panel's background: its alpha only */
    THEME_COUNT
} ThemeId;

extern const ThemeColor theme[THEME_COUNT];

/* A colour's r, g, b as three arguments (the ui_* calls take them so). */
#define THEME_RGB(id) theme[id].r, theme[id].g, theme[id].b

/* The health bar's colour at frac (0 empty, 1 full): red when low, yellow at
 * half, green when full. */
ThemeColor theme_health(float frac);

#ifdef __cplusplus
}
#endif

#endif
