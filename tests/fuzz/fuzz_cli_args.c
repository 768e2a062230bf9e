/* Fuzz harness: the option and range parser of the tool. The input is an
 * argument list, arguments separated by NUL bytes; the first byte picks
 * what reads it: the option loop of a verb (cli_parse_options over a
 * table like simulate's, then the parameter overrides), or each argument
 * as a range, an interval, a 6-vector, a number, a speed range or a
 * KEY=VALUE override. */
#include "fuzz_common.h"

#include "cli.h"

#define MAX_ARGS 64

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1)
    return 0;
  int mode = data[0] % 7;
  char *buf = malloc(size);
  if (buf == NULL)
    return 0;
  memcpy(buf, data + 1, size - 1);
  buf[size - 1] = '\0';
  char *argv[MAX_ARGS + 2];
  int argc = 0;
  argv[argc++] = (char *)"verb";
  for (char *p = buf; argc <= MAX_ARGS && p < buf + size - 1;
       p += strlen(p) + 1)
    argv[argc++] = p;
  argv[argc] = NULL;
  fuzz_quiet(1);
  cli_ctx ctx;
  cli_init(&ctx, "fuzz", argc);
  int rc = CLI_OK;
  if (mode == 0) {
    const char *nu = NULL, *out = NULL, *y0 = NULL, *y0e = NULL;
    int quiet = 0;
    const cli_opt opts[] = {
        CLI_ARG("nu", &nu),        CLI_ARG("out", &out),
        CLI_ARG("y0", &y0),        CLI_ARG("y0-euler", &y0e),
        CLI_FLAG("quiet", &quiet), CLI_OPTS_END};
    if (!cli_parse(&ctx, argc, argv, opts, "usage: fuzz\n", &rc)) {
      cli_start start;
      cli_parse_start(&ctx, y0, y0e, &start);
      cylstab_speed s;
      cli_resolve_speed(&ctx, nu, NULL, 0, &s, NULL);
    }
  } else {
    for (int i = 1; i < argc; i++) {
      double a, b, step, v[CYLSTAB_NSTATE];
      cli_speed_range r;
      switch (mode) {
      case 1:
        cli_parse_range(&ctx, "--nu", argv[i], 1, &a, &b, &step);
        break;
      case 2:
        cli_parse_interval(&ctx, "--range", argv[i], 0, &a, &b, "no step");
        break;
      case 3:
        cli_parse_vector(&ctx, "--y0", argv[i], CYLSTAB_NSTATE, v);
        break;
      case 4:
        cli_parse_positive(&ctx, "--t-end", argv[i], &a);
        break;
      case 5:
        cli_resolve_speed_range(&ctx, "--nu", argv[i], "--velocity", NULL,
                                CLI_STEP_OPTIONAL, NULL, &r);
        break;
      default:
        cylstab_params_assign(&ctx.params, argv[i], NULL);
        break;
      }
    }
  }
  cli_finish(&ctx, rc);
  fuzz_quiet(0);
  free(buf);
  return 0;
}
