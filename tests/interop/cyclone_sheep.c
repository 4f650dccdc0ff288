/* A herd sheep written in C on Eclipse Cyclone DDS, from docs/protocol.md alone: reads the
 * scenario, says hello, answers every observation with a command, leaves at RUN_ENDED. */
#include "cyclone_sheep.h"
#include "herd.h"

#include <dds/dds.h>

#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Exit statuses, as herd's agents: 0 the run ended, 2 bad input, 3 runtime failure. */
enum { kExitOk = 0, kExitBadInput = 2, kExitRuntime = 3 };

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

typedef struct {
  int domain, id;
  const char *run_id; /* NULL: the first run announced */
  double wait_s;
  int best_effort; /* --qos best_effort: the per-tick topics best effort */
} Options;

typedef struct {
  dds_entity_t pp, scenario, control, obs, cmd, hello;
  char run_id[128];
  SheepPart part;
  unsigned long long seq, received, lost, last_obs_seq;
  int observed;
  int ended;          /* RUN_ENDED samples of our run: stop answering at the first, end at the second */
  dds_time_t ended_at;
} Sheep;

/* The agents' clock for agent_recv_ns / agent_sent_ns: any steady clock of this host. */
static long long steady_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* herd-sheep's flags, as herd run --external prints them: this sheep speaks plain UDP without
 * DDS Security or a fault plan, and says so for a flag it cannot honour. */
static int parse_options(int argc, char **argv, Options *o) {
  static const struct option longs[] = {
      {"domain", required_argument, 0, 'd'}, {"id", required_argument, 0, 'i'},   {"run-id", required_argument, 0, 'r'},
      {"wait", required_argument, 0, 'w'},   {"qos", required_argument, 0, 'q'},  {"transport", required_argument, 0, 't'},
      {"log-level", required_argument, 0, 'l'}, {"keys", required_argument, 0, 'k'}, {"faults", required_argument, 0, 'f'},
      {"discovery", required_argument, 0, 's'}, {0, 0, 0, 0}};
  *o = (Options){.domain = -1, .id = -1, .wait_s = 60.0};
  int c, idx = 0;
  char *end = "";
  while ((c = getopt_long(argc, argv, "", longs, &idx)) != -1) {
    if (c == 'd') o->domain = (int)strtol(optarg, &end, 10);
    else if (c == 'i') o->id = (int)strtol(optarg, &end, 10);
    else if (c == 'w') o->wait_s = strtod(optarg, &end);
    else if (c == 'r') o->run_id = optarg;
    else if (c == 'l') continue;
    else if (c == 'q' && (strcmp(optarg, "reliable") == 0 || strcmp(optarg, "best_effort") == 0))
      o->best_effort = optarg[0] == 'b';
    else if ((c == 't' && strcmp(optarg, "udp") == 0) || (c == 's' && strcmp(optarg, "simple") == 0)) continue;
    else if (c == 'q' || c == 't' || c == 'k' || c == 'f' || c == 's')
      return fprintf(stderr, "cyclone_sheep: --%s %s: not supported (reliable or best_effort QoS, udp, simple "
                             "discovery, no DDS Security, no fault plan)\n", longs[idx].name, optarg), 0;
    else return 0;
    if (*end) return fprintf(stderr, "cyclone_sheep: --%s: '%s' is not a number\n", longs[idx].name, optarg), 0;
    end = "";
  }
  if (optind < argc || o->domain < 0 || o->domain > 230 || o->id < 1 || !(o->wait_s > 0)) {
    fprintf(stderr, "usage: cyclone_sheep --id N (>= 1) --domain D (0-230) [--run-id R] [--wait S] "
                    "[--qos reliable|best_effort]\n");
    return 0;
  }
  return 1;
}

/* docs/protocol.md, "Topics": herd/scenario and herd/control are reliable, transient-local, keep
 * last 1; herd/hello reliable, volatile, keep last 32; the per-tick topics (QoS set reliable)
 * reliable, volatile, keep last 8. Plain CDR (XCDR1), the encoding of herd's final types. */
static dds_qos_t *qos(int durable, int depth, int best_effort) {
  static const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, best_effort ? DDS_RELIABILITY_BEST_EFFORT : DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, durable ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_data_representation(q, 1, xcdr1);
  return q;
}

static dds_entity_t endpoint(dds_entity_t pp, const dds_topic_descriptor_t *type, const char *name, int writer,
                             int durable, int depth, int best_effort) {
  const dds_entity_t topic = dds_create_topic(pp, type, name, NULL, NULL);
  if (topic < 0) return fprintf(stderr, "cyclone_sheep: topic %s: %s\n", name, dds_strretcode(topic)), topic;
  dds_qos_t *q = qos(durable, depth, best_effort);
  const dds_entity_t e = writer ? dds_create_writer(pp, topic, q, NULL) : dds_create_reader(pp, topic, q, NULL);
  dds_delete_qos(q);
  if (e < 0) fprintf(stderr, "cyclone_sheep: %s on %s: %s\n", writer ? "writer" : "reader", name, dds_strretcode(e));
  return e;
}

/* Joining, step 1: the scenario of our run, in our protocol version; this sheep's part of it. */
static int take_scenario(Sheep *s, const Options *o) {
  void *samples[1] = {NULL};
  dds_sample_info_t info;
  const dds_time_t deadline = dds_time() + (dds_duration_t)(o->wait_s * 1e9);
  while (!g_stop && dds_time() < deadline) {
    if (dds_take(s->scenario, samples, &info, 1, 1) == 1) {
      const herd_msg_ScenarioAnnouncement *a = samples[0];
      int status = -1;
      char why[256];
      if (!info.valid_data || (o->run_id && strcmp(a->run_id, o->run_id) != 0)) {
        /* another run's announcement: wait on */
      } else if (a->protocol_version != herd_msg_HERD_PROTOCOL_VERSION) {
        fprintf(stderr, "cyclone_sheep: the world of run %s speaks protocol version %u, this agent %u\n", a->run_id,
                a->protocol_version, (unsigned)herd_msg_HERD_PROTOCOL_VERSION);
        status = kExitRuntime;
      } else if (!read_sheep_part(a->yaml, o->id, &s->part, why, sizeof why)) {
        fprintf(stderr, "cyclone_sheep: %s: %s\n", a->source, why);
        status = kExitBadInput;
      } else {
        snprintf(s->run_id, sizeof s->run_id, "%s", a->run_id);
        printf("sheep %d: run %s, scenario from %s, %d targets\n", o->id, s->run_id, a->source, s->part.ntargets);
        fflush(stdout);
        status = kExitOk;
      }
      dds_return_loan(s->scenario, samples, 1);
      if (status >= 0) return status;
      continue;
    }
    dds_sleepfor(DDS_MSECS(20));
  }
  fprintf(stderr, "cyclone_sheep: no scenario announced on herd/scenario within %.0f s\n", o->wait_s);
  return kExitRuntime;
}

/* Joining, steps 2 and 3: our observation reader and command writer, and the hello writer, all
 * in the participant that read the scenario. */
static int open_endpoints(Sheep *s, int id, int best_effort) {
  char obs[64], cmd[64];
  snprintf(obs, sizeof obs, "herd/obs/sheep_%d", id);
  snprintf(cmd, sizeof cmd, "herd/cmd/sheep_%d", id);
  s->obs = endpoint(s->pp, &herd_msg_Observation_desc, obs, 0, 0, 8, best_effort);
  s->cmd = endpoint(s->pp, &herd_msg_Command_desc, cmd, 1, 0, 8, best_effort);
  s->hello = endpoint(s->pp, &herd_msg_Hello_desc, "herd/hello", 1, 0, 32, 0);
  return s->obs > 0 && s->cmd > 0 && s->hello > 0;
}

static int matched(const Sheep *s) {
  dds_publication_matched_status_t c, h;
  dds_subscription_matched_status_t o;
  return dds_get_publication_matched_status(s->cmd, &c) == 0 && dds_get_publication_matched_status(s->hello, &h) == 0 &&
         dds_get_subscription_matched_status(s->obs, &o) == 0 && c.current_count > 0 && h.current_count > 0 &&
         o.current_count > 0;
}

static void say_hello(Sheep *s) {
  herd_msg_Hello hello = {.run_id = s->run_id, .agent = s->part.id,
                          .protocol_version = herd_msg_HERD_PROTOCOL_VERSION, .agent_sent_ns = steady_ns()};
  const dds_return_t r = dds_write(s->hello, &hello);
  if (r < 0) fprintf(stderr, "cyclone_sheep: hello not written: %s\n", dds_strretcode(r));
}

/* Every tick: the command for one observation, tagged with its tick, its stamp echoed. */
static void answer(Sheep *s, const herd_msg_Observation *o, long long received_ns) {
  Point seen[2] = {{0, 0}, {0, 0}};
  int found = 0;
  for (int k = 0; k < s->part.ntargets; ++k)
    for (uint32_t n = 0; n < o->neighbours._length; ++n)
      if (o->neighbours._buffer[n].id == s->part.target[k]) {
        seen[k] = (Point){o->neighbours._buffer[n].position.x, o->neighbours._buffer[n].position.y};
        ++found;
        break;
      }
  const Point dog = {o->sheepdog.x, o->sheepdog.y}, c_F = {o->c_F.x, o->c_F.y};
  const Point v = found < s->part.ntargets ? (Point){0.0, 0.0}  /* a target out of sight: stand still */
                  : sheep_velocity(&s->part, (Point){o->self.x, o->self.y}, seen, o->sees_sheepdog ? &dog : NULL,
                                   o->sees_sheepdog ? &c_F : NULL);
  ++s->received;
  if (s->last_obs_seq && o->seq > s->last_obs_seq + 1) s->lost += o->seq - s->last_obs_seq - 1;
  s->last_obs_seq = o->seq;
  herd_msg_Command c = {.run_id = s->run_id, .agent = s->part.id, .tick = o->tick, .seq = s->seq + 1,
                        .world_sent_ns = o->world_sent_ns, .agent_recv_ns = received_ns,
                        .velocity = {v.x, v.y}, .phase = herd_msg_PHASE_POSITIONING, .waypoint = 0,
                        .observations_received = s->received, .observations_lost = s->lost};
  c.agent_sent_ns = steady_ns();
  const dds_return_t r = dds_write(s->cmd, &c);
  if (r < 0) fprintf(stderr, "cyclone_sheep: tick %llu: command not written: %s\n", (unsigned long long)o->tick, dds_strretcode(r));
  else ++s->seq;
}

static void take_observations(Sheep *s) {
  void *samples[16] = {NULL};
  dds_sample_info_t infos[16];
  const dds_return_t n = dds_take(s->obs, samples, infos, 16, 16);
  const long long now = steady_ns();
  for (int i = 0; i < n; ++i) {
    const herd_msg_Observation *o = samples[i];
    if (!infos[i].valid_data || strcmp(o->run_id, s->run_id) != 0) continue;
    s->observed = 1;
    answer(s, o, now);
  }
  if (n > 0) dds_return_loan(s->obs, samples, n);
}

/* Leaving: RUN_ENDED of our run on herd/control. */
static void take_control(Sheep *s) {
  void *samples[4] = {NULL};
  dds_sample_info_t infos[4];
  const dds_return_t n = dds_take(s->control, samples, infos, 4, 4);
  for (int i = 0; i < n; ++i) {
    const herd_msg_RunControl *c = samples[i];
    if (infos[i].valid_data && c->state == herd_msg_RUN_ENDED && strcmp(c->run_id, s->run_id) == 0) {
      if (!s->ended) printf("sheep %d: the world ended the run: %s\n", s->part.id, c->reason);
      if (!s->ended) s->ended_at = dds_time();
      s->ended++;
    }
  }
  if (n > 0) dds_return_loan(s->control, samples, n);
}

/* Hello until the first observation (100 ms, doubling up to 1 s), then answer every tick until
 * RUN_ENDED; a world that is gone for 5 s without it is given up on (3). After the first RUN_ENDED
 * it waits for the world's second (sent once every reader acknowledged the first), for the
 * world's participant to go, or 5 s, as herd's own agents do (docs/protocol.md). */
static int serve(Sheep *s) {
  const dds_entity_t ws = dds_create_waitset(s->pp);
  if (ws < 0 || dds_waitset_attach(ws, dds_create_readcondition(s->obs, DDS_ANY_STATE), 0) < 0 ||
      dds_waitset_attach(ws, dds_create_readcondition(s->control, DDS_ANY_STATE), 1) < 0)
    return fprintf(stderr, "cyclone_sheep: waitset: %s\n", dds_strretcode(ws)), kExitRuntime;
  dds_time_t next_hello = 0, interval = DDS_MSECS(100), lost_since = 0;
  int seen_world = 0;
  while (!g_stop && s->ended < 2) {
    dds_waitset_wait(ws, NULL, 0, DDS_MSECS(20));
    if (!s->ended) take_observations(s);
    take_control(s);
    const dds_time_t now = dds_time();
    if (s->ended) {
      if (!matched(s) || now - s->ended_at > DDS_SECS(5)) break;
      continue;
    }
    if (matched(s)) {
      seen_world = 1, lost_since = 0;
      if (!s->observed && now >= next_hello) {
        say_hello(s);
        next_hello = now + interval;
        interval = interval * 2 > DDS_SECS(1) ? DDS_SECS(1) : interval * 2;
      }
    } else if (seen_world && !s->ended) {
      if (!lost_since) lost_since = now;
      if (now - lost_since > DDS_SECS(5)) {
        fprintf(stderr, "cyclone_sheep: the world vanished without announcing the end\n");
        return kExitRuntime;
      }
    }
  }
  printf("sheep %d: %llu commands sent, %llu observations received, %llu lost\n", s->part.id, s->seq, s->received, s->lost);
  return kExitOk;
}

int main(int argc, char **argv) {
  Options o;
  if (!parse_options(argc, argv, &o)) return kExitBadInput;
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  Sheep s;
  memset(&s, 0, sizeof s);
  s.pp = dds_create_participant(o.domain, NULL, NULL);
  if (s.pp < 0) return fprintf(stderr, "cyclone_sheep: participant: %s\n", dds_strretcode(s.pp)), kExitRuntime;
  s.scenario = endpoint(s.pp, &herd_msg_ScenarioAnnouncement_desc, "herd/scenario", 0, 1, 1, 0);
  s.control = endpoint(s.pp, &herd_msg_RunControl_desc, "herd/control", 0, 1, 1, 0);
  int status = s.scenario > 0 && s.control > 0 ? take_scenario(&s, &o) : kExitRuntime;
  if (status == kExitOk) status = open_endpoints(&s, o.id, o.best_effort) ? serve(&s) : kExitRuntime;
  if (s.ended) {
    /* The end of a run deletes no participant: a deleted one announces that it leaves, and a
     * Fast DDS 2.9.1 peer that removes it can race its lease timer and abort (docs/protocol.md). */
    fflush(stdout);
    fflush(stderr);
    _Exit(status);
  }
  dds_delete(s.pp);
  return status;
}
