/* A herd sheep on Cyclone DDS: what it takes from the scenario and the law it applies. */
#ifndef HERD_CYCLONE_SHEEP_H
#define HERD_CYCLONE_SHEEP_H

typedef struct {
  double x, y;
} Point;

/* One sheep's part of the scenario (docs/scenario.md): its out-edges and gains. */
typedef struct {
  int id;
  int ntargets;         /* 0 leader, 1 coleader or first follower, 2 ordinary follower */
  int target[2];        /* ids of j (and l), in the order of formation.edges */
  double d[2];          /* d_ij: the targets' distances in the initial positions, metres */
  int side;             /* ordinary follower: +1 left of the line j -> l in the shape, -1 right */
  double v_max;         /* m/s */
  double eta, eps_d, eps_f;
} SheepPart;

/* Reads sheep `id`'s part from the scenario text; on failure returns 0 and writes why into
 * `why` (field and problem). */
int read_sheep_part(const char *yaml, int id, SheepPart *out, char *why, unsigned why_size);

/* The velocity for one observation: `seen[k]` is the position of target[k]; `dog` and `c_F`
 * are NULL unless the world let this sheep sense the sheepdog (docs/model.md's laws). */
Point sheep_velocity(const SheepPart *s, Point self, const Point seen[2], const Point *dog, const Point *c_F);

#endif
