/* The C sheep's reading of the scenario text (docs/scenario.md) with libyaml: the formation's
 * initial positions and edges give this sheep's targets, distances and side; control its gains. */
#include "cyclone_sheep.h"

#include <yaml.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  yaml_document_t *doc;
  char *why;
  unsigned why_size;
} Reader;

static yaml_node_t *node(Reader *r, int index) { return index ? yaml_document_get_node(r->doc, index) : NULL; }

/* The value of `key` in mapping `map`, or NULL. */
static yaml_node_t *lookup(Reader *r, yaml_node_t *map, const char *key) {
  if (!map || map->type != YAML_MAPPING_NODE) return NULL;
  for (yaml_node_pair_t *p = map->data.mapping.pairs.start; p < map->data.mapping.pairs.top; ++p) {
    yaml_node_t *k = node(r, p->key);
    if (k && k->type == YAML_SCALAR_NODE && strcmp((const char *)k->data.scalar.value, key) == 0) return node(r, p->value);
  }
  return NULL;
}

static int number(Reader *r, yaml_node_t *n, const char *field, double *out) {
  char *end = NULL;
  const char *text = n && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
  if (text) *out = strtod(text, &end);
  if (!text || end == text || *end || !isfinite(*out)) {
    snprintf(r->why, r->why_size, "%s: expected a number", field);
    return 0;
  }
  return 1;
}

/* An optional number: `fallback` when the key is absent. */
static int optional(Reader *r, yaml_node_t *map, const char *key, const char *field, double fallback, double *out) {
  yaml_node_t *n = lookup(r, map, key);
  *out = fallback;
  return !n || number(r, n, field, out);
}

static int item_count(yaml_node_t *seq) {
  return seq && seq->type == YAML_SEQUENCE_NODE ? (int)(seq->data.sequence.items.top - seq->data.sequence.items.start) : -1;
}

static yaml_node_t *item(Reader *r, yaml_node_t *seq, int k) { return node(r, seq->data.sequence.items.start[k]); }

/* [x, y] (or [i, j] read as numbers). */
static int pair(Reader *r, yaml_node_t *n, const char *field, double out[2]) {
  if (item_count(n) != 2) {
    snprintf(r->why, r->why_size, "%s: expected a list of two numbers", field);
    return 0;
  }
  return number(r, item(r, n, 0), field, &out[0]) && number(r, item(r, n, 1), field, &out[1]);
}

/* The initial position (and max_speed) of sheep `id`; 0 when it is not in formation.sheep. */
static int sheep_position(Reader *r, yaml_node_t *sheep, int id, Point *p, double *v_max) {
  for (int k = 0; k < item_count(sheep); ++k) {
    double sid = 0, xy[2];
    yaml_node_t *s = item(r, sheep, k);
    if (!number(r, lookup(r, s, "id"), "formation.sheep.id", &sid)) return 0;
    if ((int)sid != id) continue;
    if (!pair(r, lookup(r, s, "position"), "formation.sheep.position", xy)) return 0;
    *p = (Point){xy[0], xy[1]};
    return optional(r, s, "max_speed", "formation.sheep.max_speed", *v_max, v_max);
  }
  snprintf(r->why, r->why_size, "formation.sheep: no sheep %d", id);
  return 0;
}

/* Out-edges i -> j of sheep `id`, with d_ij from the initial positions. */
static int targets(Reader *r, yaml_node_t *formation, SheepPart *s, Point self) {
  yaml_node_t *edges = lookup(r, formation, "edges"), *sheep = lookup(r, formation, "sheep");
  Point shape[2];
  s->ntargets = 0;
  for (int k = 0; k < item_count(edges); ++k) {
    double ij[2], ignored = 0;
    if (!pair(r, item(r, edges, k), "formation.edges", ij)) return 0;
    if ((int)ij[0] != s->id) continue;
    if (s->ntargets == 2) {
      snprintf(r->why, r->why_size, "formation.edges: sheep %d has more than two out-edges", s->id);
      return 0;
    }
    const int n = s->ntargets++;
    s->target[n] = (int)ij[1];
    if (!sheep_position(r, sheep, s->target[n], &shape[n], &ignored)) return 0;
    const double dx = self.x - shape[n].x, dy = self.y - shape[n].y;
    s->d[n] = sqrt(dx * dx + dy * dy);
  }
  /* cross(p_l - p_j, p_i - p_j) >= 0: the follower sits left of j -> l. */
  const double ax = shape[1].x - shape[0].x, ay = shape[1].y - shape[0].y;
  const double bx = self.x - shape[0].x, by = self.y - shape[0].y;
  s->side = s->ntargets < 2 || ax * by - ay * bx >= 0.0 ? 1 : -1;
  return 1;
}

static int read_part(Reader *r, int id, SheepPart *s) {
  yaml_node_t *root = yaml_document_get_root_node(r->doc);
  yaml_node_t *formation = lookup(r, root, "formation"), *control = lookup(r, root, "control");
  Point self;
  s->id = id;
  if (!formation) {
    snprintf(r->why, r->why_size, "formation: missing");
    return 0;
  }
  if (!optional(r, formation, "max_speed", "formation.max_speed", 1.0, &s->v_max)) return 0;
  if (!sheep_position(r, lookup(r, formation, "sheep"), id, &self, &s->v_max)) return 0;
  return targets(r, formation, s, self) && optional(r, control, "eta", "control.eta", 1.0, &s->eta) &&
         optional(r, control, "eps_d", "control.eps_d", 0.01, &s->eps_d) &&
         optional(r, control, "eps_f", "control.eps_f", 0.05, &s->eps_f);
}

int read_sheep_part(const char *yaml, int id, SheepPart *out, char *why, unsigned why_size) {
  yaml_parser_t parser;
  yaml_document_t doc;
  Reader r = {&doc, why, why_size};
  memset(out, 0, sizeof *out);
  if (!yaml_parser_initialize(&parser)) return snprintf(why, why_size, "(yaml): out of memory"), 0;
  yaml_parser_set_input_string(&parser, (const unsigned char *)yaml, strlen(yaml));
  int ok = yaml_parser_load(&parser, &doc);
  if (!ok) snprintf(why, why_size, "(yaml): %s at line %lu", parser.problem ? parser.problem : "not YAML",
                    (unsigned long)parser.problem_mark.line + 1);
  yaml_parser_delete(&parser);
  if (!ok) return 0;
  ok = read_part(&r, id, out);
  yaml_document_delete(&doc);
  return ok;
}
