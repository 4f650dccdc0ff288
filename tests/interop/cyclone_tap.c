/* A second DDS vendor on herd's wire: reads a run's topics with Eclipse Cyclone DDS, writes JSON lines. */
#include "herd.h"

#include <cjson/cJSON.h>
#include <dds/dds.h>

#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Exit statuses, as herd's: 0 the end was announced, 2 bad input, 3 runtime failure or timeout. */
enum { kExitOk = 0, kExitBadInput = 2, kExitRuntime = 3 };
enum { kMaxSheep = 999, kTakeBatch = 64 };

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

typedef struct {
  int domain;
  int sheep;
  const char *out;
  const char *names_file;
  int best_effort;
  double timeout_s;
  double linger_s;
} Options;

typedef enum { kObservation, kScenario, kControl } Kind;

typedef struct {
  char name[64];
  Kind kind;
  dds_entity_t reader;
  int matched;  /* a writer has been matched (announced once on stdout) */
  long samples; /* valid samples written */
} Tap;

/* The steady clock herd's processes stamp world_sent_ns with: on one host the two compare. */
static long long steady_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static void usage(FILE *to) {
  fprintf(to,
          "usage: cyclone_tap --domain D --sheep N --out FILE [--qos reliable|best_effort] [--timeout S] [--linger S]\n"
          "       cyclone_tap --domain D --check-names FILE\n"
          "Reads herd/obs/sheep_1..N, herd/obs/sheepdog, herd/scenario and herd/control of a herd run with\n"
          "Cyclone DDS and writes one JSON object per sample to FILE; ends when herd/control says the run ended.\n"
          "--check-names creates a topic for every name in FILE (one a line) and lists those refused.\n"
          "Exit: 0 end announced (or every name accepted), 2 bad input or a refused name, 3 DDS failure,\n"
          "timeout (default 120 s) or a stop signal.\n");
}

static int parse_options(int argc, char **argv, Options *o) {
  static const struct option longs[] = {{"domain", required_argument, 0, 'd'},  {"sheep", required_argument, 0, 'n'},
                                        {"out", required_argument, 0, 'o'},     {"qos", required_argument, 0, 'q'},
                                        {"timeout", required_argument, 0, 't'}, {"linger", required_argument, 0, 'l'},
                                        {"check-names", required_argument, 0, 'c'}, {"help", no_argument, 0, 'h'},
                                        {0, 0, 0, 0}};
  *o = (Options){.domain = -1, .sheep = -1, .timeout_s = 120.0, .linger_s = 0.5};
  int c, idx = 0;
  char *end;
  while ((c = getopt_long(argc, argv, "", longs, &idx)) != -1) {
    switch (c) {
      case 'd': o->domain = (int)strtol(optarg, &end, 10); if (end == optarg || *end || o->domain < 0 || o->domain > 230) goto bad; break;
      case 'n': o->sheep = (int)strtol(optarg, &end, 10); if (end == optarg || *end || o->sheep < 1 || o->sheep > kMaxSheep) goto bad; break;
      case 'o': o->out = optarg; break;
      case 'c': o->names_file = optarg; break;
      case 't': o->timeout_s = strtod(optarg, &end); if (end == optarg || *end || !(o->timeout_s > 0)) goto bad; break;
      case 'l': o->linger_s = strtod(optarg, &end); if (end == optarg || *end || !(o->linger_s >= 0)) goto bad; break;
      case 'q':
        if (strcmp(optarg, "reliable") == 0) o->best_effort = 0;
        else if (strcmp(optarg, "best_effort") == 0) o->best_effort = 1;
        else goto bad;
        break;
      case 'h': usage(stdout); exit(kExitOk);
      default: usage(stderr); return 0;
    }
    continue;
  bad:
    fprintf(stderr, "cyclone_tap: --%s: '%s' is not valid (domain 0-230, sheep 1-%d, qos reliable|best_effort, "
                    "timeout > 0, linger >= 0)\n", longs[idx].name, optarg, kMaxSheep);
    return 0;
  }
  if (optind < argc) {
    fprintf(stderr, "cyclone_tap: unexpected argument '%s'\n", argv[optind]);
    usage(stderr);
    return 0;
  }
  if (o->domain < 0 || (!o->names_file && (o->sheep < 0 || !o->out))) {
    fprintf(stderr, "cyclone_tap: --domain is required, and --sheep and --out unless --check-names\n");
    usage(stderr);
    return 0;
  }
  return 1;
}

/* QoS that herd's Fast DDS offers (config/herd_profiles.xml) satisfy. Reliability, durability and
 * liveliness are request-versus-offer: a reliable or best-effort request matches a reliable writer,
 * transient-local needs a transient-local writer, and the default (infinite) liveliness lease is the
 * only one herd's per-tick writers satisfy, since they offer no lease. History is the reader's
 * own: KEEP_ALL, so a slow take never overwrites a tick. */
static dds_qos_t *durable_qos(void) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  return q;
}

static dds_qos_t *per_tick_qos(int best_effort) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, best_effort ? DDS_RELIABILITY_BEST_EFFORT : DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  return q;
}

static cJSON *vec2(herd_msg_Vec2 v) {
  const double xy[2] = {v.x, v.y};
  return cJSON_CreateDoubleArray(xy, 2);
}

static cJSON *observation_json(const char *topic, const herd_msg_Observation *o) {
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "topic", topic);
  cJSON_AddStringToObject(j, "run_id", o->run_id);
  cJSON_AddNumberToObject(j, "tick", (double)o->tick);
  cJSON_AddNumberToObject(j, "seq", (double)o->seq);
  cJSON_AddNumberToObject(j, "world_sent_ns", (double)o->world_sent_ns);
  cJSON_AddNumberToObject(j, "t", o->t);
  cJSON_AddBoolToObject(j, "sees_sheepdog", o->sees_sheepdog);
  cJSON_AddItemToObject(j, "self", vec2(o->self));
  cJSON_AddItemToObject(j, "sheepdog", vec2(o->sheepdog));
  cJSON_AddItemToObject(j, "c_F", vec2(o->c_F));
  cJSON *ns = cJSON_AddArrayToObject(j, "neighbours");
  for (uint32_t i = 0; i < o->neighbours._length; ++i) {
    cJSON *n = cJSON_CreateObject();
    cJSON_AddNumberToObject(n, "id", o->neighbours._buffer[i].id);
    cJSON_AddItemToObject(n, "position", vec2(o->neighbours._buffer[i].position));
    cJSON_AddItemToArray(ns, n);
  }
  return j;
}

static cJSON *scenario_json(const char *topic, const herd_msg_ScenarioAnnouncement *s) {
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "topic", topic);
  cJSON_AddStringToObject(j, "run_id", s->run_id);
  cJSON_AddStringToObject(j, "source", s->source);
  cJSON_AddStringToObject(j, "yaml", s->yaml);
  cJSON_AddNumberToObject(j, "protocol_version", s->protocol_version);
  return j;
}

static cJSON *control_json(const char *topic, const herd_msg_RunControl *c) {
  cJSON *j = cJSON_CreateObject();
  cJSON_AddStringToObject(j, "topic", topic);
  cJSON_AddStringToObject(j, "run_id", c->run_id);
  static const char *const states[] = {"waiting", "ticking", "ended"};
  cJSON_AddStringToObject(j, "state", c->state <= herd_msg_RUN_ENDED ? states[c->state] : "?");
  cJSON_AddNumberToObject(j, "tick", (double)c->tick);
  cJSON_AddStringToObject(j, "reason", c->reason);
  cJSON_AddNumberToObject(j, "exit_code", c->exit_code);
  return j;
}

static int write_line(FILE *out, cJSON *j) {
  char *text = cJSON_PrintUnformatted(j);
  cJSON_Delete(j);
  if (!text) return 0;
  const int ok = fprintf(out, "%s\n", text) > 0;
  cJSON_free(text);
  return ok;
}

/* Takes everything a reader holds; returns -1 on a DDS or write error, else 1 when an end was announced. */
static int drain(Tap *tap, FILE *out) {
  void *samples[kTakeBatch];
  dds_sample_info_t infos[kTakeBatch];
  int ended = 0;
  for (;;) {
    memset(samples, 0, sizeof samples);
    const dds_return_t n = dds_take(tap->reader, samples, infos, kTakeBatch, kTakeBatch);
    if (n < 0) {
      fprintf(stderr, "cyclone_tap: taking from %s: %s\n", tap->name, dds_strretcode(n));
      return -1;
    }
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      cJSON *j = tap->kind == kObservation ? observation_json(tap->name, samples[i])
                 : tap->kind == kScenario  ? scenario_json(tap->name, samples[i])
                                           : control_json(tap->name, samples[i]);
      if (tap->kind == kControl && ((herd_msg_RunControl *)samples[i])->state == herd_msg_RUN_ENDED) ended = 1;
      ++tap->samples;
      if (!write_line(out, j)) {
        dds_return_loan(tap->reader, samples, n);
        fprintf(stderr, "cyclone_tap: writing a line failed\n");
        return -1;
      }
    }
    if (n > 0) dds_return_loan(tap->reader, samples, n);
    if (n < kTakeBatch) return ended;
  }
}

static dds_entity_t make_reader(dds_entity_t pp, const dds_topic_descriptor_t *type, const char *name,
                                const dds_qos_t *qos) {
  const dds_entity_t topic = dds_create_topic(pp, type, name, NULL, NULL);
  if (topic < 0) {
    fprintf(stderr, "cyclone_tap: topic %s: %s\n", name, dds_strretcode(topic));
    return topic;
  }
  const dds_entity_t reader = dds_create_reader(pp, topic, qos, NULL);
  if (reader < 0) fprintf(stderr, "cyclone_tap: reader on %s: %s\n", name, dds_strretcode(reader));
  return reader;
}

static dds_entity_t participant(int domain) {
  const dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) fprintf(stderr, "cyclone_tap: participant on domain %d: %s\n", domain, dds_strretcode(pp));
  return pp;
}

/* Every line of the file is a topic name; each must be accepted by dds_create_topic. */
static int check_names(const Options *o) {
  FILE *in = fopen(o->names_file, "r");
  if (!in) {
    fprintf(stderr, "cyclone_tap: %s: cannot be read\n", o->names_file);
    return kExitBadInput;
  }
  const dds_entity_t pp = participant(o->domain);
  if (pp < 0) {
    fclose(in);
    return kExitRuntime;
  }
  char line[512];
  int count = 0, refused = 0, number = 0;
  while (fgets(line, sizeof line, in)) {
    ++number;
    line[strcspn(line, "\r\n")] = '\0';
    if (!line[0]) continue;
    ++count;
    const dds_entity_t t = dds_create_topic(pp, &herd_msg_Observation_desc, line, NULL, NULL);
    if (t < 0) {
      ++refused;
      fprintf(stderr, "cyclone_tap: %s: line %d: topic name '%s' refused by Cyclone DDS: %s\n", o->names_file,
              number, line, dds_strretcode(t));
    }
  }
  fclose(in);
  dds_delete(pp);
  printf("%d names, %d accepted, %d refused\n", count, count - refused, refused);
  if (count == 0) {
    fprintf(stderr, "cyclone_tap: %s: no topic names\n", o->names_file);
    return kExitBadInput;
  }
  return refused ? kExitBadInput : kExitOk;
}

static int tap_run(const Options *o) {
  FILE *out = fopen(o->out, "w");
  if (!out) {
    fprintf(stderr, "cyclone_tap: %s: cannot be written\n", o->out);
    return kExitBadInput;
  }
  const dds_entity_t pp = participant(o->domain);
  if (pp < 0) {
    fclose(out);
    return kExitRuntime;
  }
  const int ntaps = o->sheep + 3;
  Tap *taps = calloc((size_t)ntaps, sizeof *taps);
  dds_qos_t *durable = durable_qos(), *per_tick = per_tick_qos(o->best_effort);
  const dds_entity_t ws = dds_create_waitset(pp);
  int status = kExitRuntime;
  for (int i = 0; i < ntaps; ++i) {
    Tap *t = &taps[i];
    const dds_topic_descriptor_t *type = &herd_msg_Observation_desc;
    const dds_qos_t *qos = per_tick;
    t->kind = kObservation;
    /* The names as common/dds/include/herd/dds/topics.hpp spells them (C cannot include it; the
     * interop tests fail if the two part). */
    if (i < o->sheep) {
      snprintf(t->name, sizeof t->name, "herd/obs/sheep_%d", i + 1);
    } else if (i == o->sheep) {
      snprintf(t->name, sizeof t->name, "herd/obs/sheepdog");
    } else if (i == o->sheep + 1) {
      snprintf(t->name, sizeof t->name, "herd/scenario");
      t->kind = kScenario, type = &herd_msg_ScenarioAnnouncement_desc, qos = durable;
    } else {
      snprintf(t->name, sizeof t->name, "herd/control");
      t->kind = kControl, type = &herd_msg_RunControl_desc, qos = durable;
    }
    t->reader = make_reader(pp, type, t->name, qos);
    if (t->reader < 0) goto done;
    const dds_entity_t cond = dds_create_readcondition(t->reader, DDS_ANY_STATE);
    if (cond < 0 || dds_waitset_attach(ws, cond, (dds_attach_t)i) < 0) goto done;
    /* Wake on a match too, to say when this vendor's reader met herd's writer. */
    if (dds_set_status_mask(t->reader, DDS_SUBSCRIPTION_MATCHED_STATUS) < 0 ||
        dds_waitset_attach(ws, t->reader, (dds_attach_t)i) < 0)
      goto done;
  }
  printf("ready: %d readers on domain %d\n", ntaps, o->domain);
  fflush(stdout);

  const dds_time_t deadline = dds_time() + (dds_duration_t)(o->timeout_s * 1e9);
  dds_time_t end_at = 0; /* set when the end is announced: keep draining for the linger */
  while (!g_stop) {
    const dds_time_t now = dds_time();
    if (end_at && now >= end_at) {
      status = kExitOk;
      break;
    }
    if (!end_at && now >= deadline) {
      fprintf(stderr, "cyclone_tap: no end announcement on herd/control within %.0f s\n", o->timeout_s);
      break;
    }
    const dds_return_t woke = dds_waitset_wait(ws, NULL, 0, DDS_MSECS(50));
    if (woke < 0) {
      fprintf(stderr, "cyclone_tap: waiting: %s\n", dds_strretcode(woke));
      break;
    }
    int failed = 0;
    for (int i = 0; i < ntaps; ++i) {
      dds_subscription_matched_status_t m; /* reading it also resets the waitset's trigger */
      if (dds_get_subscription_matched_status(taps[i].reader, &m) < 0 || m.total_count == 0 || taps[i].matched) continue;
      taps[i].matched = 1;
      printf("matched: %s at %lld ns (steady clock, as world_sent_ns)\n", taps[i].name, steady_ns());
      fflush(stdout);
    }
    for (int i = 0; i < ntaps && !failed; ++i) {
      const int r = drain(&taps[i], out);
      if (r < 0) failed = 1;
      if (r > 0 && !end_at) end_at = dds_time() + (dds_duration_t)(o->linger_s * 1e9);
    }
    if (failed) break;
  }
  if (g_stop) fprintf(stderr, "cyclone_tap: stopped by a signal\n");
  for (int i = 0; i < ntaps; ++i) printf("%s: %ld samples\n", taps[i].name, taps[i].samples);
done:
  if (fclose(out) != 0 && status == kExitOk) {
    fprintf(stderr, "cyclone_tap: %s: write failed\n", o->out);
    status = kExitRuntime;
  }
  dds_delete_qos(durable);
  dds_delete_qos(per_tick);
  dds_delete(pp);
  free(taps);
  return status;
}

int main(int argc, char **argv) {
  Options o;
  if (!parse_options(argc, argv, &o)) return kExitBadInput;
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  return o.names_file ? check_names(&o) : tap_run(&o);
}
