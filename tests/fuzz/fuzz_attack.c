/* fuzz_attack: libFuzzer harness for the JSON readers (attack and rig files).
 *
 * Any input must be rejected cleanly or accepted; an accepted attack must
 * validate, serialise, and read back to the same attack, bit for bit. */
#include "io/attack.h"
#include "base/mem.h"
#include "sim/rig.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static Rig rig;
    static int ready;
    if (!ready) {
        Err e;
        if (rig_load_builtin(&rig, &e))
            abort();
        ready = 1;
    }
    Err e;
    Attack a;
    if (attack_parse(&rig, (const char *)data, size, "fuzz", &a, &e) == ERR_OK) {
        if (attack_check(&rig, &a, &e) != ERR_OK)
            abort();
        char *text = attack_to_json(&a);
        if (!text)
            abort();
        Attack back;
        if (attack_parse(&rig, text, strlen(text), "round trip", &back, &e) != ERR_OK)
            abort();
        if (memcmp(&a, &back, sizeof a) != 0)
            abort();
        mem_free(text);
        AttackStats stats;
        attack_stats(&rig, &a, NULL, &stats);
        if (stats.active_ticks < 1 || !(stats.reach_m >= 0.0f))
            abort();
    } else if (e.msg[0] == '\0') {
        abort(); /* every rejection says why */
    }
    Rig other;
    if (rig_parse(&other, (const char *)data, size, "fuzz", &e) != ERR_OK && e.msg[0] == '\0')
        abort();
    return 0;
}
