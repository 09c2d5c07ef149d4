/* fuzz_proto_seeds: writes one file per sample message (proto_samples) into
 * the folder given, the seed corpus of fuzz_proto. */
#include "proto_samples.h"

#include <stdio.h>

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: fuzz_proto_seeds FOLDER\n");
        return 2;
    }
    static ProtoMsg samples[PROTO_SAMPLES_MAX];
    int n = proto_samples(samples, PROTO_SAMPLES_MAX);
    for (int i = 0; i < n; i++) {
        uint8_t buf[PROTO_MAX_MESSAGE];
        size_t len = 0;
        Err e;
        if (proto_encode(&samples[i], buf, sizeof buf, &len, &e)) {
            fprintf(stderr, "fuzz_proto_seeds: %s: %s\n", proto_type_name(samples[i].type), e.msg);
            return 1;
        }
        char path[1024];
        snprintf(path, sizeof path, "%s/seed-%02d-%s", argv[1], i,
                 proto_type_name(samples[i].type));
        FILE *f = fopen(path, "wb");
        if (!f || fwrite(buf, 1, len, f) != len || fclose(f) != 0) {
            fprintf(stderr, "fuzz_proto_seeds: cannot write %s\n", path);
            return 1;
        }
    }
    printf("%d seeds in %s\n", n, argv[1]);
    return 0;
}
