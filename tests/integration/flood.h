/* flood: hostile hosts, for test_flood and fight-bench's flood group.
 *
 * What one host can throw at fightd: datagrams over ENet's 4096-byte MTU; an
 * ENet connect sent from port 0 through a raw socket (CAP_NET_RAW); ENet hosts
 * bound to an address of their own (127.0.0.2, ...: one "host" each on
 * loopback) that connect and then never say hello; connects that vanish
 * before the handshake ends; and raw requests on an ENet peer. Also what the
 * flood benchmark measures: a process's resident memory and a file's size. Nothing here
 * asserts: each call returns what happened, the caller judges.
 */
#ifndef FIGHT_FLOOD_H
#define FIGHT_FLOOD_H

#include <enet/enet.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

/* Connection events seen on an attacking host. */
typedef struct FloodCount {
    int connected, disconnected, received;
} FloodCount;

/* An ENet client host bound to ip ("127.0.0.2"), room for peers peers; NULL
 * when the address cannot be bound. */
ENetHost *flood_host(const char *ip, size_t peers);
/* Starts n connects from host to 127.0.0.1:port (no wait). */
int flood_connect(ENetHost *host, int port, int n);
/* Services host for ms milliseconds, destroying packets and counting events
 * into c (may be NULL). */
void flood_service(ENetHost *host, int ms, FloodCount *c);
/* n connects from one host of ip that vanish: sent, then the host is
 * destroyed without a word. Returns the connects sent. */
int flood_vanish(const char *ip, int port, int n);

/* n datagrams of size bytes (any content) to 127.0.0.1:port. Returns how many
 * the kernel took. */
int flood_datagrams(int port, size_t size, int n);

/* The bytes of a real ENet connect, captured from an ENet client connecting to
 * a socket of ours. Returns the length, or 0. */
size_t flood_connect_datagram(uint8_t *buf, size_t cap);
/* Sends payload to 127.0.0.1:port with UDP source port 0, through a raw
 * socket. -1 with errno EPERM without CAP_NET_RAW. */
int flood_send_from_port0(int port, const uint8_t *payload, size_t len, int times);

/* The encoded hello of protocol PROTO_VERSION (software as given, no checks),
 * and an encoded request of type with no body fields set. */
size_t flood_hello(uint8_t *buf, size_t cap, uint32_t request_id, const char *software);
size_t flood_request(uint8_t *buf, size_t cap, int type, uint32_t request_id);
/* Sends bytes reliably on channel 0 of peer (queued; flushed by the next
 * service). */
int flood_send(ENetPeer *peer, const uint8_t *bytes, size_t len);

/* VmRSS of pid in KiB (0 if unreadable); a file's size (-1 if missing). */
long flood_rss_kb(pid_t pid);
long flood_file_size(const char *path);
/* Monotonic milliseconds. */
double flood_ms(void);

#endif
