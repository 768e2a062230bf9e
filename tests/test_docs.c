/* The documentation cannot rot: every example command in README.md runs and
 * succeeds (into a scratch folder, leaving results/ alone); README names
 * every package mk/deps.sh installs, docs/README.md every doc, library.md
 * every installed header, regimes.md the --floquet columns; and
 * analyses/default.ini lists every parameter key with exactly the library's
 * default. Run from the top of the tree (make test does). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include "cylstab/cylinder/params.h"

#include <dirent.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* What results/ holds, one line per entry (name, size, modification
 * time), into buf; "absent" when there is no such folder. */
static void results_listing(char *buf, size_t cap) {
  buf[0] = '\0';
  DIR *d = opendir("results");
  if (d == NULL) {
    snprintf(buf, cap, "absent");
    return;
  }
  size_t len = 0;
  const struct dirent *e;
  while ((e = readdir(d)) != NULL) {
    char path[600];
    struct stat st;
    snprintf(path, sizeof path, "results/%s", e->d_name);
    if (stat(path, &st) != 0)
      continue;
    int n = snprintf(buf + len, cap - len, "%s %lld %lld.%09ld\n", e->d_name,
                     (long long)st.st_size, (long long)st.st_mtim.tv_sec,
                     st.st_mtim.tv_nsec);
    if (n < 0 || (size_t)n >= cap - len)
      break;
    len += (size_t)n;
  }
  closedir(d);
}

/* args with every path under results/ (a word that begins with it) moved
 * into dir/results/, into out. */
static void into_scratch(const char *args, const char *dir, char *out,
                         size_t cap) {
  size_t len = 0;
  out[0] = '\0';
  for (const char *a = args; *a != '\0'; a++) {
    int word_start = a == args || a[-1] == ' ' || a[-1] == '=';
    const char *add = NULL;
    char one[2] = {*a, '\0'};
    char moved[320];
    if (word_start && strncmp(a, "results/", 8) == 0) {
      snprintf(moved, sizeof moved, "%s/results/", dir);
      add = moved;
      a += 7;
    } else {
      add = one;
    }
    size_t n = strlen(add);
    assert_true(len + n < cap);
    memcpy(out + len, add, n + 1);
    len += n;
  }
}

/* Lines of README.md of the form "$ bin/cylstab ARGS": run each with the
 * tool under test and expect exit status 0 and, where --out names a file,
 * that file. The files the README writes to results/ go to a scratch
 * folder instead: results/ (the user's maps and charts) is left as it was,
 * entry for entry. */
static void readme_examples_should_run(void **state) {
  (void)state;
  FILE *f = fopen("README.md", "r");
  assert_non_null(f);
  static char before[65536], after[65536];
  results_listing(before, sizeof before);
  char scratch[300];
  support_tmp_path(scratch, sizeof scratch, "readme");
  char sub[320];
  snprintf(sub, sizeof sub, "%s/results", scratch);
  assert_int_equal(mkdir(scratch, 0755), 0);
  assert_int_equal(mkdir(sub, 0755), 0);
  char line[1024];
  int n = 0;
  while (fgets(line, sizeof line, f) != NULL) {
    const char *prefix = "$ bin/cylstab ";
    if (strncmp(line, prefix, strlen(prefix)) != 0)
      continue;
    line[strcspn(line, "\n")] = '\0';
    char args[2048];
    into_scratch(line + strlen(prefix), scratch, args, sizeof args);
    char cmd[2400];
    snprintf(cmd, sizeof cmd, "%s %s > /dev/null", support_tool(), args);
    const char *out = strstr(args, "--out ");
    char path[512] = "";
    if (out != NULL) {
      sscanf(out + 6, "%511s", path);
      remove(path);
    }
    int rc = system(cmd);
    if (rc != 0)
      print_error("README example failed (status %d): %s\n", rc, cmd);
    assert_int_equal(rc, 0);
    if (path[0] != '\0') {
      struct stat st;
      assert_int_equal(stat(path, &st), 0);
      assert_true(st.st_size > 0);
    }
    n++;
  }
  fclose(f);
  assert_true(n >= 2); /* the README does show examples */
  results_listing(after, sizeof after);
  if (strcmp(before, after) != 0)
    print_error(
        "the README examples changed results/:\nbefore:\n%s\nafter:\n%s\n",
        before, after);
  assert_string_equal(before, after);
}

struct seen {
  char keys[128][32];
  size_t n;
  int bad_section;
};

static int collect(void *user, const char *section, const char *name,
                   const char *value) {
  (void)value;
  struct seen *s = user;
  const cylstab_param_info *info = cylstab_params_find(name);
  if (info == NULL || strcmp(info->section, section) != 0)
    s->bad_section++;
  if (s->n < 128)
    snprintf(s->keys[s->n++], sizeof s->keys[0], "%s", name);
  return 1;
}

static void default_ini_should_list_every_key_with_its_default(void **state) {
  (void)state;
  struct seen s;
  memset(&s, 0, sizeof s);
  assert_int_equal(ini_parse("analyses/default.ini", collect, &s), 0);
  assert_int_equal(s.bad_section, 0);
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    const cylstab_param_info *info = cylstab_params_info(i);
    int found = 0;
    for (size_t j = 0; j < s.n; j++)
      found += strcmp(s.keys[j], info->key) == 0;
    if (found != 1)
      print_error("analyses/default.ini: key %s appears %d times\n", info->key,
                  found);
    assert_int_equal(found, 1);
  }
  /* Loaded on top of a parameter set with every number changed, the file
   * must give back the defaults exactly. */
  cylstab_params def, loaded;
  cylstab_params_default(&def);
  cylstab_params_default(&loaded);
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    const cylstab_param_info *info = cylstab_params_info(i);
    if (info->type == CYLSTAB_PARAM_DOUBLE && !info->optional)
      *(double *)((char *)&loaded + info->offset) *= 3.0;
  }
  cylstab_diag diag;
  assert_int_equal(cylstab_params_load(&loaded, "analyses/default.ini", &diag),
                   CYLSTAB_OK);
  for (size_t i = 0; i < cylstab_params_count(); i++) {
    char a[64], b[64];
    cylstab_params_format(&def, i, a, sizeof a);
    cylstab_params_format(&loaded, i, b, sizeof b);
    if (strcmp(a, b) != 0)
      print_error("default.ini: %s = %s, library default %s\n",
                  cylstab_params_info(i)->key, b, a);
    assert_string_equal(a, b);
  }
}

/* The whole of a text file, malloc'd (NULL if it cannot be read). */
static char *slurp_all(const char *path) {
  FILE *f = fopen(path, "rb");
  if (f == NULL)
    return NULL;
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  assert_non_null(buf);
  size_t got;
  while ((got = fread(buf + n, 1, cap - n - 1, f)) > 0) {
    n += got;
    if (n + 1 == cap) {
      cap *= 2;
      buf = realloc(buf, cap);
      assert_non_null(buf);
    }
  }
  buf[n] = '\0';
  fclose(f);
  return buf;
}

/* README's list of the Debian packages `make deps` installs is the list
 * mk/deps.sh installs (its PKGS line), every one named. */
static void readme_should_name_every_package_of_deps(void **state) {
  (void)state;
  char *deps = slurp_all("mk/deps.sh");
  char *readme = slurp_all("README.md");
  assert_non_null(deps);
  assert_non_null(readme);
  const char *p = strstr(deps, "\nPKGS=\"");
  assert_non_null(p);
  p += strlen("\nPKGS=\"");
  const char *end = strchr(p, '"');
  assert_non_null(end);
  int n = 0;
  while (p < end) {
    size_t len = strcspn(p, " \"");
    if (len > 0) {
      char pkg[64];
      assert_true(len < sizeof pkg);
      memcpy(pkg, p, len);
      pkg[len] = '\0';
      if (strstr(readme, pkg) == NULL)
        print_error("README.md does not name the package %s of mk/deps.sh\n",
                    pkg);
      assert_non_null(strstr(readme, pkg));
      n++;
    }
    p += len + (p[len] == ' ');
  }
  assert_true(n >= 10);
  free(deps);
  free(readme);
}

/* docs/README.md, the index, links every other doc of docs/. */
static void docs_index_should_list_every_doc(void **state) {
  (void)state;
  char *index = slurp_all("docs/README.md");
  assert_non_null(index);
  DIR *d = opendir("docs");
  assert_non_null(d);
  const struct dirent *e;
  int n = 0;
  while ((e = readdir(d)) != NULL) {
    size_t len = strlen(e->d_name);
    if (len < 4 || strcmp(e->d_name + len - 3, ".md") != 0 ||
        strcmp(e->d_name, "README.md") == 0)
      continue;
    char link[300];
    snprintf(link, sizeof link, "](%s)", e->d_name);
    if (strstr(index, link) == NULL)
      print_error("docs/README.md does not list docs/%s\n", e->d_name);
    assert_non_null(strstr(index, link));
    n++;
  }
  closedir(d);
  assert_true(n >= 8);
  free(index);
}

/* docs/library.md gives every installed header of a layer its line in
 * that layer's list ("- `NAME.h` — ..." after "The core," or "The
 * cylinder,"). */
static void library_md_should_describe_every_header(void **state) {
  (void)state;
  char *doc = slurp_all("docs/library.md");
  assert_non_null(doc);
  const char *layers[] = {"core", "cylinder"};
  const char *starts[] = {"\nThe core, ", "\nThe cylinder, "};
  for (int l = 0; l < 2; l++) {
    const char *sec = strstr(doc, starts[l]);
    assert_non_null(sec);
    const char *sec_end = strstr(sec + 1, "\n\n");
    sec_end = sec_end != NULL ? strstr(sec_end + 2, "\n\n") : NULL;
    assert_non_null(sec_end);
    char dir[64];
    snprintf(dir, sizeof dir, "include/cylstab/%s", layers[l]);
    DIR *d = opendir(dir);
    assert_non_null(d);
    const struct dirent *e;
    int n = 0;
    while ((e = readdir(d)) != NULL) {
      size_t len = strlen(e->d_name);
      if (len < 3 || strcmp(e->d_name + len - 2, ".h") != 0)
        continue;
      char item[300];
      snprintf(item, sizeof item, "`%s`", e->d_name);
      const char *at = strstr(sec, item);
      int found = at != NULL && at < sec_end;
      if (!found)
        print_error("docs/library.md does not describe %s/%s\n", dir,
                    e->d_name);
      assert_true(found);
      n++;
    }
    closedir(d);
    assert_true(n >= 10);
  }
  assert_non_null(strstr(doc, "`<cylstab.h>`"));
  assert_non_null(strstr(doc, "`<cylstab/version.h>`"));
  free(doc);
}

/* docs/regimes.md names the columns the map's --floquet cross-check
 * writes (those between tau_integrated and note of the CSV's header) as
 * the tool writes them. */
static void regimes_md_should_name_the_floquet_columns(void **state) {
  (void)state;
  char csv[300], cmd[800];
  support_tmp_path(csv, sizeof csv, "floquet.csv");
  snprintf(cmd, sizeof cmd,
           "%s map --nu 1:1.02:0.01 --floquet --quiet --out %s 2>/dev/null",
           support_tool(), csv);
  assert_int_equal(system(cmd), 0);
  char head[2048];
  FILE *f = fopen(csv, "r");
  assert_non_null(f);
  assert_non_null(fgets(head, sizeof head, f));
  fclose(f);
  head[strcspn(head, "\n")] = '\0';
  char *doc = slurp_all("docs/regimes.md");
  assert_non_null(doc);
  const char *p = strstr(head, "tau_integrated,");
  const char *end = strstr(head, ",note");
  assert_non_null(p);
  assert_non_null(end);
  p += strlen("tau_integrated,");
  int n = 0;
  while (p < end) {
    size_t len = strcspn(p, ",");
    char name[80];
    assert_true(len + 3 < sizeof name);
    snprintf(name, sizeof name, "`%.*s`", (int)len, p);
    if (strstr(doc, name) == NULL)
      print_error("docs/regimes.md does not name the column %s\n", name);
    assert_non_null(strstr(doc, name));
    n++;
    p += len + 1;
  }
  assert_int_equal(n, 4);
  free(doc);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(readme_examples_should_run),
      cmocka_unit_test(default_ini_should_list_every_key_with_its_default),
      cmocka_unit_test(readme_should_name_every_package_of_deps),
      cmocka_unit_test(docs_index_should_list_every_doc),
      cmocka_unit_test(library_md_should_describe_every_header),
      cmocka_unit_test(regimes_md_should_name_the_floquet_columns),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
