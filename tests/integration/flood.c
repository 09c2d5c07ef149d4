/* flood: hostile hosts (see flood.h). */
#define _POSIX_C_SOURCE 200809L
#include "flood.h"

#include "net/proto.h"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <netinet/udp.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

double flood_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

ENetHost *flood_host(const char *ip, size_t peers)
{
    ENetAddress addr;
    memset(&addr, 0, sizeof addr);
    if (enet_address_set_host_ip(&addr, ip) != 0)
        return NULL;
    addr.port = 0;
    return enet_host_create(&addr, peers, PROTO_CHANNELS, 0, 0);
}

int flood_connect(ENetHost *host, int port, int n)
{
    ENetAddress to;
    memset(&to, 0, sizeof to);
    enet_address_set_host_ip(&to, "127.0.0.1");
    to.port = (enet_uint16)port;
    int started = 0;
    for (int i = 0; i < n; i++)
        if (enet_host_connect(host, &to, PROTO_CHANNELS, 0))
            started++;
    enet_host_flush(host);
    return started;
}

void flood_service(ENetHost *host, int ms, FloodCount *c)
{
    double end = flood_ms() + ms;
    ENetEvent ev;
    for (;;) {
        double left = end - flood_ms();
        if (left <= 0)
            break;
        int r = enet_host_service(host, &ev, (enet_uint32)(left < 10 ? left : 10));
        while (r > 0) {
            if (ev.type == ENET_EVENT_TYPE_CONNECT && c)
                c->connected++;
            else if (ev.type == ENET_EVENT_TYPE_DISCONNECT && c)
                c->disconnected++;
            else if (ev.type == ENET_EVENT_TYPE_RECEIVE) {
                if (c)
                    c->received++;
                enet_packet_destroy(ev.packet);
            }
            r = enet_host_check_events(host, &ev);
        }
    }
}

int flood_vanish(const char *ip, int port, int n)
{
    ENetHost *host = flood_host(ip, (size_t)n);
    if (!host)
        return 0;
    int sent = flood_connect(host, port, n);
    enet_host_destroy(host); /* not a word more: the server is left waiting */
    return sent;
}

static int flood_udp_to(int port, struct sockaddr_in *to)
{
    memset(to, 0, sizeof *to);
    to->sin_family = AF_INET;
    to->sin_port = htons((uint16_t)port);
    to->sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return socket(AF_INET, SOCK_DGRAM, 0);
}

int flood_datagrams(int port, size_t size, int n)
{
    struct sockaddr_in to;
    int fd = flood_udp_to(port, &to);
    if (fd < 0)
        return 0;
    uint8_t *junk = malloc(size);
    int sent = 0;
    if (junk) {
        memset(junk, 'x', size);
        for (int i = 0; i < n; i++)
            if (sendto(fd, junk, size, 0, (struct sockaddr *)&to, sizeof to) == (ssize_t)size)
                sent++;
    }
    free(junk);
    close(fd);
    return sent;
}

size_t flood_connect_datagram(uint8_t *buf, size_t cap)
{
    int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0)
        return 0;
    struct sockaddr_in me;
    memset(&me, 0, sizeof me);
    me.sin_family = AF_INET;
    me.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t ml = sizeof me;
    size_t got = 0;
    if (bind(fd, (struct sockaddr *)&me, sizeof me) == 0 &&
        getsockname(fd, (struct sockaddr *)&me, &ml) == 0) {
        ENetHost *host = enet_host_create(NULL, 1, PROTO_CHANNELS, 0, 0);
        if (host) {
            flood_connect(host, ntohs(me.sin_port), 1);
            struct pollfd pfd = {fd, POLLIN, 0};
            if (poll(&pfd, 1, 2000) == 1) {
                ssize_t n = recv(fd, buf, cap, 0);
                got = n > 0 ? (size_t)n : 0;
            }
            enet_host_destroy(host);
        }
    }
    close(fd);
    return got;
}

int flood_send_from_port0(int port, const uint8_t *payload, size_t len, int times)
{
    int fd = socket(AF_INET, SOCK_RAW, IPPROTO_UDP);
    if (fd < 0)
        return -1;
    uint8_t packet[4096];
    if (len + sizeof(struct udphdr) > sizeof packet) {
        close(fd);
        errno = EMSGSIZE;
        return -1;
    }
    /* The kernel writes the IP header; the UDP header is ours: source port 0,
     * no checksum (allowed over IPv4). */
    struct udphdr udp;
    memset(&udp, 0, sizeof udp);
    udp.uh_sport = 0;
    udp.uh_dport = htons((uint16_t)port);
    udp.uh_ulen = htons((uint16_t)(sizeof udp + len));
    memcpy(packet, &udp, sizeof udp);
    memcpy(packet + sizeof udp, payload, len);
    struct sockaddr_in to;
    memset(&to, 0, sizeof to);
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    int sent = 0;
    for (int i = 0; i < times; i++)
        if (sendto(fd, packet, sizeof udp + len, 0, (struct sockaddr *)&to, sizeof to) > 0)
            sent++;
    close(fd);
    return sent;
}

size_t flood_hello(uint8_t *buf, size_t cap, uint32_t request_id, const char *software)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = PROTO_HELLO;
    m.request_id = request_id;
    m.u.hello.version = PROTO_VERSION;
    snprintf(m.u.hello.software, sizeof m.u.hello.software, "%s", software);
    snprintf(m.u.hello.software_version, sizeof m.u.hello.software_version, "0");
    size_t len = 0;
    return proto_encode(&m, buf, cap, &len, NULL) ? 0 : len;
}

size_t flood_request(uint8_t *buf, size_t cap, int type, uint32_t request_id)
{
    ProtoMsg m;
    memset(&m, 0, sizeof m);
    m.type = (uint8_t)type;
    m.request_id = request_id;
    if (type == PROTO_ATTACK_LIST)
        m.u.list.limit = PROTO_LIST_MAX;
    size_t len = 0;
    return proto_encode(&m, buf, cap, &len, NULL) ? 0 : len;
}

int flood_send(ENetPeer *peer, const uint8_t *bytes, size_t len)
{
    ENetPacket *pk = enet_packet_create(bytes, len, ENET_PACKET_FLAG_RELIABLE);
    if (!pk)
        return -1;
    if (enet_peer_send(peer, PROTO_CHANNEL_RELIABLE, pk) < 0) {
        enet_packet_destroy(pk);
        return -1;
    }
    return 0;
}

long flood_rss_kb(pid_t pid)
{
    char path[64], line[256];
    snprintf(path, sizeof path, "/proc/%ld/status", (long)pid);
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    long kb = 0;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "VmRSS: %ld kB", &kb) == 1)
            break;
    fclose(f);
    return kb;
}

long flood_file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fclose(f);
    return n;
}
