/* The documentation cannot rot: every example command in README.md runs and
 * succeeds, and analyses/default.ini lists every parameter key with exactly
 * the library's default. Run from the top of the tree (make test does). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "support.h"

#include "cylstab/cylinder/params.h"

#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Lines of README.md of the form "$ bin/cylstab ARGS": run each with the
 * tool under test and expect exit status 0 and, where --out names a file,
 * that file. */
static void readme_examples_should_run(void **state) {
  (void)state;
  FILE *f = fopen("README.md", "r");
  assert_non_null(f);
  mkdir("results", 0755);
  char line[1024];
  int n = 0;
  while (fgets(line, sizeof line, f) != NULL) {
    const char *prefix = "$ bin/cylstab ";
    if (strncmp(line, prefix, strlen(prefix)) != 0)
      continue;
    line[strcspn(line, "\n")] = '\0';
    const char *args = line + strlen(prefix);
    char cmd[1400];
    snprintf(cmd, sizeof cmd, "%s %s > /dev/null", support_tool(), args);
    const char *out = strstr(args, "--out ");
    char path[256] = "";
    if (out != NULL) {
      sscanf(out + 6, "%255s", path);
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(readme_examples_should_run),
      cmocka_unit_test(default_ini_should_list_every_key_with_its_default),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
