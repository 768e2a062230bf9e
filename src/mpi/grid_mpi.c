/* The MPI engine of a grid map; see grid_mpi.h.
 *
 * Messages (MPI_COMM_WORLD):
 *   TAG_READY  rank k -> 0   one thread of k wants a row (no payload)
 *   TAG_ROW    0 -> k        the row (uint64), or NO_ROW: no more rows
 *   TAG_RESULT k -> 0        a row done: header {row, status, len0, len1,
 *                            len2} (uint64) then the three fields' bytes,
 *                            or for a failed row the message as field 0
 *   TAG_DONE   k -> 0        k has no rows left and has sent every result
 * Rank 0 answers every READY, with a row while there are rows and NO_ROW
 * after; a rank says DONE once it has been told NO_ROW and its threads
 * have finished. */
#include "grid_mpi.h"

#include <errno.h>
#include <mpi.h>
#include <omp.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { TAG_READY = 1, TAG_ROW = 2, TAG_RESULT = 3, TAG_DONE = 4 };
#define NO_ROW UINT64_MAX
#define HEADER_WORDS 5
/* The talking thread's sleep when there is nothing to do, ns: short beside
 * a row (~0.1 s), long enough to cost no measurable CPU. */
#define IDLE_NS 1000000L
/* A rank's exit code when talking to rank 0 failed. */
#define EXIT_MPI_FAILED 1

/* A finished row on its way to rank 0. */
typedef struct result {
  struct result *next;
  size_t row;
  int status;
  char *fields[CYLSTAB_MAPGRID_FIELDS];
  char message[320];
} result;

/* The computing threads of one rank and what they share with its talking
 * thread (under mu). */
typedef struct pool {
  pthread_mutex_t mu;
  pthread_cond_t work;
  size_t *queue; /* rows handed to this rank, not yet taken */
  size_t q_head, q_len, q_cap;
  size_t need;                /* threads waiting for a row, not yet asked for */
  int stop;                   /* no more rows will come */
  int alive;                  /* computing threads not yet finished */
  result *done;               /* finished rows, newest first */
  volatile sig_atomic_t halt; /* stop computing (rank 0 gave up) */
  const cylstab_mapgrid *g;
  const cylstab_params *base;
  cylstab_map_opts tmpl;
} pool;

static int pool_init(pool *p, const cylstab_mapgrid *g,
                     const cylstab_params *base, const cylstab_map_opts *tmpl,
                     int threads) {
  memset(p, 0, sizeof *p);
  p->q_cap = (size_t)threads + 1;
  p->queue = malloc(p->q_cap * sizeof *p->queue);
  if (p->queue == NULL)
    return CYLSTAB_ERR_NOMEM;
  pthread_mutex_init(&p->mu, NULL);
  pthread_cond_init(&p->work, NULL);
  p->alive = threads;
  p->g = g;
  p->base = base;
  p->tmpl = *tmpl;
  p->tmpl.progress = NULL;
  p->tmpl.progress_user = NULL;
  p->tmpl.cancel = &p->halt;
  return CYLSTAB_OK;
}

static void pool_free(pool *p) {
  pthread_mutex_destroy(&p->mu);
  pthread_cond_destroy(&p->work);
  free(p->queue);
}

/* Under mu: hand a row to the threads. */
static void pool_push(pool *p, size_t row) {
  p->queue[(p->q_head + p->q_len++) % p->q_cap] = row;
  pthread_cond_signal(&p->work);
}

static void pool_stop(pool *p) {
  pthread_mutex_lock(&p->mu);
  p->stop = 1;
  pthread_cond_broadcast(&p->work);
  pthread_mutex_unlock(&p->mu);
}

/* Under mu: take the finished rows, oldest first. */
static result *pool_take(pool *p) {
  result *r = NULL;
  while (p->done != NULL) { /* reverse */
    result *n = p->done->next;
    p->done->next = r;
    r = p->done;
    p->done = n;
  }
  return r;
}

/* A computing thread: rows until there are no more. */
static void compute(pool *p) {
  for (;;) {
    pthread_mutex_lock(&p->mu);
    p->need++;
    while (p->q_len == 0 && !p->stop)
      pthread_cond_wait(&p->work, &p->mu);
    if (p->q_len == 0) {
      p->alive--;
      pthread_mutex_unlock(&p->mu);
      return;
    }
    size_t row = p->queue[p->q_head];
    p->q_head = (p->q_head + 1) % p->q_cap;
    p->q_len--;
    pthread_mutex_unlock(&p->mu);
    result *r = calloc(1, sizeof *r);
    cylstab_diag d;
    cylstab_diag_clear(&d);
    int st = r == NULL ? CYLSTAB_ERR_NOMEM
                       : cylstab_mapgrid_run_row(p->g, p->base, &p->tmpl, row,
                                                 1, r->fields, &d);
    if (r == NULL) /* nothing to report it with: stop this rank */
      st = CYLSTAB_ERR_NOMEM;
    pthread_mutex_lock(&p->mu);
    if (r != NULL) {
      r->row = row;
      r->status = st;
      snprintf(r->message, sizeof r->message, "%s", d.message);
      r->next = p->done;
      p->done = r;
    } else {
      p->halt = 1;
    }
    pthread_mutex_unlock(&p->mu);
  }
}

static void result_free(result *r) {
  cylstab_mapgrid_fields_free(r->fields);
  free(r);
}

static void idle(void) {
  struct timespec ts = {0, IDLE_NS};
  nanosleep(&ts, NULL);
}

/* ---- packing ---- */

static int send_result(const result *r) {
  uint64_t h[HEADER_WORDS] = {(uint64_t)r->row, (uint64_t)(int64_t)r->status, 0,
                              0, 0};
  const char *parts[CYLSTAB_MAPGRID_FIELDS] = {NULL, NULL, NULL};
  if (r->status == CYLSTAB_OK)
    for (int k = 0; k < CYLSTAB_MAPGRID_FIELDS; k++)
      parts[k] = r->fields[k];
  else
    parts[0] = r->message;
  size_t total = sizeof h;
  for (int k = 0; k < CYLSTAB_MAPGRID_FIELDS; k++) {
    h[2 + k] = parts[k] != NULL ? (uint64_t)strlen(parts[k]) : 0;
    total += (size_t)h[2 + k];
  }
  char *buf = malloc(total);
  if (buf == NULL || total > (size_t)INT32_MAX) {
    free(buf);
    return CYLSTAB_ERR_NOMEM;
  }
  memcpy(buf, h, sizeof h);
  size_t pos = sizeof h;
  for (int k = 0; k < CYLSTAB_MAPGRID_FIELDS; k++) {
    memcpy(buf + pos, parts[k] != NULL ? parts[k] : "", (size_t)h[2 + k]);
    pos += (size_t)h[2 + k];
  }
  int rc = MPI_Send(buf, (int)total, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
  free(buf);
  return rc == MPI_SUCCESS ? CYLSTAB_OK : CYLSTAB_ERR_IO;
}

/* Receive the RESULT that st announces into a result (NULL: out of memory
 * or a malformed message). */
static result *recv_result(const MPI_Status *st, size_t n_rows) {
  int count = 0;
  MPI_Get_count(st, MPI_BYTE, &count);
  char *buf = malloc(count > 0 ? (size_t)count : 1);
  result *r = calloc(1, sizeof *r);
  int ok = buf != NULL && r != NULL &&
           MPI_Recv(buf, count, MPI_BYTE, st->MPI_SOURCE, TAG_RESULT,
                    MPI_COMM_WORLD, MPI_STATUS_IGNORE) == MPI_SUCCESS &&
           (size_t)count >= HEADER_WORDS * sizeof(uint64_t);
  uint64_t h[HEADER_WORDS];
  if (ok) {
    memcpy(h, buf, sizeof h);
    size_t total = sizeof h;
    for (int k = 0; k < CYLSTAB_MAPGRID_FIELDS; k++)
      total += (size_t)h[2 + k];
    ok = total == (size_t)count && h[0] < n_rows;
  }
  size_t pos = sizeof h;
  if (ok) {
    r->row = (size_t)h[0];
    r->status = (int)(int64_t)h[1];
    for (int k = 0; k < CYLSTAB_MAPGRID_FIELDS && ok; k++) {
      size_t n = (size_t)h[2 + k];
      if (r->status == CYLSTAB_OK) {
        r->fields[k] = malloc(n + 1);
        ok = r->fields[k] != NULL;
        if (ok) {
          memcpy(r->fields[k], buf + pos, n);
          r->fields[k][n] = '\0';
        }
      } else if (k == 0)
        snprintf(r->message, sizeof r->message, "%.*s",
                 (int)(n < sizeof r->message ? n : sizeof r->message - 1),
                 buf + pos);
      pos += n;
    }
  }
  free(buf);
  if (!ok && r != NULL) {
    result_free(r);
    r = NULL;
  }
  return r;
}

/* ---- rank 0 ---- */

typedef struct root {
  size_t *by_rank; /* rows computed by each rank */
  const cylstab_mapgrid *g;
  const cylstab_mapgrid_run_opts *ro;
  cylstab_journal *j;
  cylstab_mapgrid_report *rep;
  int *where; /* per row: the rank computing it, -1 none */
  size_t n_running;
  cylstab_mapgrid_progress pr;
  size_t per_row;
  int failed; /* the journal or MPI failed: stop */
  cylstab_diag *diag;
} root;

/* A row back from rank src: journal it, or record its failure. */
static void settle(root *rt, result *r, int src) {
  /* a row cut short by the stop stays among the rows in progress */
  if (rt->where[r->row] >= 0 && r->status != CYLSTAB_INTERRUPTED) {
    rt->where[r->row] = -1;
    rt->n_running--;
  }
  if (r->status == CYLSTAB_OK) {
    if (cylstab_journal_append(rt->j, r->row, (const char *const *)r->fields,
                               rt->diag) != CYLSTAB_OK)
      rt->failed = 1;
    else {
      rt->by_rank[src]++;
      rt->rep->n_computed++;
      rt->pr.rows_done++;
      rt->pr.points_done += rt->per_row;
      if (rt->ro->progress != NULL)
        rt->ro->progress(&rt->pr, rt->ro->progress_user);
    }
  } else if (r->status == CYLSTAB_INTERRUPTED) {
    /* counted among the rows in progress when the run stops */
  } else if (cylstab_mapgrid_report_fail(rt->rep, r->row, src, r->status,
                                         r->message) != CYLSTAB_OK)
    rt->failed = 1;
  result_free(r);
}

static int send_row(int dest, uint64_t row) {
  return MPI_Send(&row, 1, MPI_UINT64_T, dest, TAG_ROW, MPI_COMM_WORLD) ==
                 MPI_SUCCESS
             ? CYLSTAB_OK
             : CYLSTAB_ERR_IO;
}

/* Rank 0's talking thread: rows to its own threads and the other ranks,
 * results into the journal, until every row is done and every rank has
 * said DONE, or the run stops (cancel, journal or MPI failure). */
static int root_loop(root *rt, pool *p, grid_mpi *m, const size_t *todo,
                     size_t n_todo) {
  size_t next = 0;
  int workers_done = 0;
  const volatile sig_atomic_t *cancel = rt->ro->cancel;
  for (;;) {
    int busy = 0;
    int stopping = rt->failed || (cancel != NULL && *cancel);
    /* this rank's threads */
    pthread_mutex_lock(&p->mu);
    while (p->need > 0 && !stopping && next < n_todo) {
      size_t row = todo[next++];
      rt->where[row] = 0;
      rt->n_running++;
      pool_push(p, row);
      p->need--;
      busy = 1;
    }
    if ((p->need > 0 && next >= n_todo) || stopping) {
      p->stop = 1;
      pthread_cond_broadcast(&p->work);
    }
    if (stopping)
      p->halt = 1;
    result *mine = pool_take(p);
    int alive = p->alive;
    pthread_mutex_unlock(&p->mu);
    for (result *r = mine, *n; r != NULL; r = n) {
      n = r->next;
      settle(rt, r, 0);
      busy = 1;
    }
    /* the other ranks */
    int flag = 0;
    MPI_Status st;
    while (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag,
                      &st) == MPI_SUCCESS &&
           flag) {
      busy = 1;
      int src = st.MPI_SOURCE;
      if (st.MPI_TAG == TAG_READY) {
        MPI_Recv(NULL, 0, MPI_BYTE, src, TAG_READY, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        uint64_t row = NO_ROW;
        if (!stopping && next < n_todo) {
          row = (uint64_t)todo[next++];
          rt->where[row] = src;
          rt->n_running++;
        }
        if (send_row(src, row) != CYLSTAB_OK)
          rt->failed =
              cylstab_diag_set(rt->diag, CYLSTAB_ERR_IO, "mpi", 0,
                               "sending a row to rank %d failed", src) != 0;
      } else if (st.MPI_TAG == TAG_RESULT) {
        result *r = recv_result(&st, rt->g->n_rows);
        if (r == NULL)
          rt->failed =
              cylstab_diag_set(rt->diag, CYLSTAB_ERR_IO, "mpi", 0,
                               "a malformed result from rank %d", src) != 0;
        else
          settle(rt, r, src);
      } else if (st.MPI_TAG == TAG_DONE) {
        MPI_Recv(NULL, 0, MPI_BYTE, src, TAG_DONE, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        workers_done++;
      } else { /* not ours: take it out of the way */
        MPI_Recv(NULL, 0, MPI_BYTE, src, st.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
      }
      stopping = rt->failed || (cancel != NULL && *cancel);
    }
    if (stopping && alive == 0)
      return rt->failed ? CYLSTAB_ERR_IO : CYLSTAB_INTERRUPTED;
    if (next >= n_todo && alive == 0 && rt->n_running == 0 &&
        workers_done == m->size - 1) {
      m->clean = 1;
      return CYLSTAB_OK;
    }
    if (!busy)
      idle();
  }
}

int grid_mpi_run(const cylstab_mapgrid *g, const cylstab_params *base,
                 const cylstab_map_opts *tmpl,
                 const cylstab_mapgrid_run_opts *ro, cylstab_journal *j,
                 cylstab_mapgrid_report *rep, cylstab_diag *diag, void *user) {
  grid_mpi *m = user;
  m->clean = 0;
  memset(rep, 0, sizeof *rep);
  size_t *todo = malloc(g->n_rows * sizeof *todo);
  int *where = malloc(g->n_rows * sizeof *where);
  pool p;
  if (todo == NULL || where == NULL ||
      pool_init(&p, g, base, tmpl, ro->threads) != CYLSTAB_OK) {
    free(todo);
    free(where);
    grid_mpi_release(user);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "mpi", 0, "out of memory");
  }
  size_t n_todo = 0;
  for (size_t r = 0; r < g->n_rows; r++) {
    where[r] = -1;
    if (!cylstab_journal_has(j, r))
      todo[n_todo++] = r;
  }
  rep->n_resumed = g->n_rows - n_todo;
  size_t *by_rank = calloc((size_t)m->size, sizeof *by_rank);
  if (by_rank == NULL) {
    free(todo);
    free(where);
    pool_free(&p);
    grid_mpi_release(user);
    return cylstab_diag_set(diag, CYLSTAB_ERR_NOMEM, "mpi", 0, "out of memory");
  }
  root rt = {by_rank, g, ro, j, rep, where, 0, {0, 0, 0, 0, 0, 0}, 0, 0, diag};
  rt.per_row = cylstab_map_points(tmpl);
  rt.pr.rows_total = g->n_rows;
  rt.pr.rows_done = rt.pr.rows_resumed = rep->n_resumed;
  rt.pr.points_total = g->n_rows * rt.per_row;
  rt.pr.points_done = rt.pr.points_resumed = rep->n_resumed * rt.per_row;
  if (ro->progress != NULL)
    ro->progress(&rt.pr, ro->progress_user);
  int st = CYLSTAB_OK;
  int team = 0;
#pragma omp parallel num_threads(ro->threads + 1)
  {
    /* the team the runtime gave (OMP_THREAD_LIMIT may give fewer) */
#pragma omp single
    {
      team = omp_get_num_threads();
      p.alive = team - 1;
    }
    if (team < 2) {
      if (omp_get_thread_num() == 0)
        st = cylstab_diag_set(diag, CYLSTAB_ERR_INPUT, "mpi", 0,
                              "rank 0 got %d thread(s) of the %d asked for "
                              "(OMP_THREAD_LIMIT?): one talks, the others "
                              "compute",
                              team, ro->threads + 1);
    } else if (omp_get_thread_num() == 0)
      st = root_loop(&rt, &p, m, todo, n_todo);
    else
      compute(&p);
  }
  if (team < 2)
    grid_mpi_release(user);
  /* rows in progress when the run stopped, with their ranks */
  if (st != CYLSTAB_OK && rt.n_running > 0) {
    rep->running = malloc(rt.n_running * sizeof *rep->running);
    rep->running_rank = malloc(rt.n_running * sizeof *rep->running_rank);
    for (size_t r = 0;
         rep->running != NULL && rep->running_rank != NULL && r < g->n_rows;
         r++)
      if (where[r] >= 0) {
        rep->running[rep->n_running] = r;
        rep->running_rank[rep->n_running++] = where[r];
      }
  }
  cylstab_mapgrid_report_sort(rep);
  /* where the rows went (the tool's own note, on rank 0's standard error) */
  if (rep->n_computed > 0) {
    fprintf(stderr,
            "cylstab-mpi: map: rows computed per rank (%d thread%s "
            "each):",
            ro->threads, ro->threads == 1 ? "" : "s");
    for (int k = 0; k < m->size; k++)
      fprintf(stderr, " %d: %zu%s", k, by_rank[k],
              k + 1 < m->size ? "," : "\n");
  }
  free(by_rank);
  /* results that came back after the stop are not needed */
  for (result *r = pool_take(&p), *n; r != NULL; r = n) {
    n = r->next;
    result_free(r);
  }
  pool_free(&p);
  free(todo);
  free(where);
  if (st == CYLSTAB_INTERRUPTED)
    return cylstab_diag_set(diag, st, "mpi", 0,
                            "stopped on request: %zu of %zu rows done",
                            cylstab_journal_count(j), g->n_rows);
  if (st == CYLSTAB_OK && rep->n_failed > 0)
    return cylstab_diag_set(diag, CYLSTAB_ERR_SOLVER, "mpi", 0,
                            "%zu of %zu rows failed", rep->n_failed, g->n_rows);
  return st;
}

void grid_mpi_release(void *user) {
  grid_mpi *m = user;
  int done = 0;
  while (done < m->size - 1) {
    MPI_Status st;
    if (MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st) !=
        MPI_SUCCESS)
      return;
    MPI_Recv(NULL, 0, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (st.MPI_TAG == TAG_READY)
      send_row(st.MPI_SOURCE, NO_ROW);
    else if (st.MPI_TAG == TAG_DONE)
      done++;
  }
  m->clean = 1;
}

int grid_mpi_agree(int ok, void *user) {
  (void)user;
  int all = 0;
  if (MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD) !=
      MPI_SUCCESS)
    return 0;
  return all;
}

/* ---- the other ranks ---- */

/* Talking failed: let the threads finish (their rows are lost; rank 0
 * lists them as in progress) and give up. */
static int worker_fail(pool *p) {
  p->halt = 1;
  pool_stop(p);
  return EXIT_MPI_FAILED;
}

static int worker_loop(pool *p) {
  size_t outstanding = 0;
  int told_stop = 0;
  for (;;) {
    int busy = 0;
    pthread_mutex_lock(&p->mu);
    size_t need = p->need;
    p->need = 0;
    result *mine = pool_take(p);
    int alive = p->alive;
    pthread_mutex_unlock(&p->mu);
    for (result *r = mine, *n; r != NULL; r = n) {
      n = r->next;
      int st = send_result(r);
      result_free(r);
      if (st != CYLSTAB_OK)
        return worker_fail(p);
      busy = 1;
    }
    for (size_t k = 0; k < need && !told_stop; k++) {
      if (MPI_Send(NULL, 0, MPI_BYTE, 0, TAG_READY, MPI_COMM_WORLD) !=
          MPI_SUCCESS)
        return worker_fail(p);
      outstanding++;
      busy = 1;
    }
    int flag = 0;
    while (outstanding > 0 &&
           MPI_Iprobe(0, TAG_ROW, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE) ==
               MPI_SUCCESS &&
           flag) {
      uint64_t row;
      MPI_Recv(&row, 1, MPI_UINT64_T, 0, TAG_ROW, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      outstanding--;
      busy = 1;
      if (row == NO_ROW) {
        told_stop = 1;
        pool_stop(p);
      } else {
        pthread_mutex_lock(&p->mu);
        pool_push(p, (size_t)row);
        pthread_mutex_unlock(&p->mu);
      }
    }
    if (told_stop && outstanding == 0 && alive == 0 && mine == NULL) {
      pthread_mutex_lock(&p->mu);
      int left = p->done != NULL;
      pthread_mutex_unlock(&p->mu);
      if (!left) {
        MPI_Send(NULL, 0, MPI_BYTE, 0, TAG_DONE, MPI_COMM_WORLD);
        return 0;
      }
    }
    if (!busy)
      idle();
  }
}

int grid_mpi_serve(const cylstab_mapgrid *g, const cylstab_params *base,
                   const cylstab_map_opts *tmpl, int threads, void *user) {
  grid_mpi *m = user;
  m->clean = 0;
  pool p;
  if (pool_init(&p, g, base, tmpl, threads) != CYLSTAB_OK)
    return EXIT_MPI_FAILED;
  int rc = 0;
  int team = 0;
#pragma omp parallel num_threads(threads + 1)
  {
#pragma omp single
    {
      team = omp_get_num_threads();
      p.alive = team - 1;
    }
    if (team < 2) {
      /* nobody to compute here: say done at once, the others carry on */
      if (omp_get_thread_num() == 0 && MPI_Send(NULL, 0, MPI_BYTE, 0, TAG_DONE,
                                                MPI_COMM_WORLD) != MPI_SUCCESS)
        rc = EXIT_MPI_FAILED;
    } else if (omp_get_thread_num() == 0)
      rc = worker_loop(&p);
    else
      compute(&p);
  }
  pool_free(&p);
  m->clean = rc == 0;
  return rc;
}
