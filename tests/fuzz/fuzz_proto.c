/* fuzz_proto: libFuzzer harness for the wire decoder. Any input must decode
 * cleanly or fail with a message; whatever decodes must re-encode to exactly
 * the input (the decoder accepts canonical encodings only) and decode again to
 * the same message. */
#include "net/proto.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static ProtoMsg m, again;
    static uint8_t buf[PROTO_MAX_MESSAGE];
    Err e;
    e.msg[0] = '\0';
    if (proto_decode(data, size, &m, &e) != 0) {
        if (e.msg[0] == '\0')
            abort(); /* every failure says why */
        return 0;
    }
    size_t len = 0;
    if (proto_encode(&m, buf, sizeof buf, &len, &e) != 0)
        abort();
    if (len != size || memcmp(buf, data, size) != 0)
        abort();
    if (proto_decode(buf, len, &again, &e) != 0)
        abort();
    size_t len2 = 0;
    static uint8_t buf2[PROTO_MAX_MESSAGE];
    if (proto_encode(&again, buf2, sizeof buf2, &len2, &e) != 0 || len2 != len ||
        memcmp(buf, buf2, len) != 0)
        abort();
    return 0;
}
