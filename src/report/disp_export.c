/* disp_export.c: a dispersion's files (disp_export.h): the definition's echo, the lines
 * of samples.jsonl, summary.json, sensitivity.json, the table and the page. */
#include <config.h>

#include "disp_export.h"
#include "export.h"
#include "inputs.h"
#include "report_io.h"
#include "stats.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* What a spilled run's summary.json says of its intervals. */
#define AP_DISP_EXACT_BOOT "exact: the 2.5 % and 97.5 % points of the bootstrap distribution of the order " \
	"statistic x_(r) nearest each percentile, P*(X*_(r) <= x_(i)) = P(Binomial(n, i/n) >= r), no resampling"

/* --- small helpers ------------------------------------------------------------------ */

static void put_num(FILE *f, double x)
{
	char buf[64];

	if (!isfinite(x)) {
		fputs("null", f);
		return;
	}
	ap_format_double(buf, sizeof buf, x);
	fputs(buf, f);
}

static void put_jstr(FILE *f, const char *s)
{
	putc('"', f);
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;

		if (c == '"' || c == '\\') {
			putc('\\', f);
			putc(c, f);
		} else if (c < 0x20) {
			fprintf(f, "\\u%04x", c);
		} else {
			putc(c, f);
		}
	}
	putc('"', f);
}

/* --- the definition's echo (definition.json) ------------------------------------------ */

static void echo_input(struct ap_json *j, const struct ap_disp_input *in)
{
	const struct ap_dist *d = &in->dist;

	ap_json_object(j, NULL);
	ap_json_string(j, "name", in->name);
	ap_json_string(j, "distribution", ap_dist_kind_name(d->kind));
	if (d->kind == AP_DIST_NORMAL || d->kind == AP_DIST_TRUNCNORMAL)
		ap_json_number(j, "sd", d->sd);
	if (d->kind != AP_DIST_NORMAL) {
		ap_json_number(j, "lo", d->lo);
		if (d->kind == AP_DIST_TRIANGULAR)
			ap_json_number(j, "mode", d->mode);
		ap_json_number(j, "hi", d->hi);
	}
	ap_json_bool(j, "scale", in->scale);
	ap_json_number(j, "nominal", in->nominal);
	ap_json_end(j, '}');
}

/* The threshold's test as the definition writes it: "apogee_m >= 1100000". */
void ap_disp_export_threshold_text(char *buf, size_t size, const struct ap_disp_threshold *t)
{
	char num[64];

	ap_format_double(num, sizeof num, t->value);
	snprintf(buf, size, "%s %s %s", ap_disp_output_name((size_t)t->output), ap_disp_op_name(t->op), num);
}

void ap_disp_export_definition_json(FILE *f, const struct ap_disp_def *d, const struct ap_vehicle *v,
                                    const struct ap_flight_opts *o, uint64_t hash_value)
{
	struct ap_json j;
	char hash[32], test[160];
	size_t i;

	snprintf(hash, sizeof hash, "%016llx", (unsigned long long)hash_value);
	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	ap_json_string(&j, "definition_hash", hash);
	ap_json_uint(&j, "samples", d->samples);
	ap_json_uint(&j, "seed", d->seed);
	ap_json_string(&j, "vehicle", v->name);
	ap_json_number(&j, "payload_kg", v->payload);
	ap_json_string(&j, "method", ap_method_name(o->method));
	ap_json_number(&j, "dt_s", o->method == AP_METHOD_DOPRI5 ? NAN : o->dt);
	ap_json_number(&j, "rtol", o->method == AP_METHOD_DOPRI5 ? o->rtol : NAN);
	ap_json_number(&j, "atol", o->method == AP_METHOD_DOPRI5 ? o->atol : NAN);
	ap_json_bool(&j, "drag", o->drag);
	ap_json_string(&j, "gravity", ap_gravity_name(o->gravity));
	ap_json_number(&j, "t_max_s", o->t_max);
	ap_json_array(&j, "inputs");
	for (i = 0; i < d->ninputs; i++)
		echo_input(&j, &d->input[i]);
	ap_json_end(&j, ']');
	ap_json_array(&j, "thresholds");
	for (i = 0; i < d->nthresholds; i++) {
		char line[256];

		ap_disp_export_threshold_text(test, sizeof test, &d->threshold[i]);
		snprintf(line, sizeof line, "%s: %s", d->threshold[i].name, test);
		ap_json_string(&j, NULL, line);
	}
	ap_json_end(&j, ']');
	if (d->have_stop)
		ap_json_string(&j, "stop", d->stop_text);
	ap_json_array(&j, "outputs");
	for (i = 0; i < d->nout; i++)
		ap_json_string(&j, NULL, ap_disp_output_name(i));
	ap_json_end(&j, ']');
	ap_json_end(&j, '}');
	fputc('\n', f);
}

/* The echo is ours: one member a line. */
int ap_disp_export_definition_read(const char *text, struct ap_disp_def *d, uint64_t *hash)
{
	const char *p = text, *q;
	char line[512], name[64];
	int in_thr = 0, in_out = 0, have = 0;
	struct ap_diag dd;

	memset(d, 0, sizeof *d);
	while (*p) {
		size_t n = (q = strchr(p, '\n')) ? (size_t)(q - p) : strlen(p);
		const char *s = line;

		snprintf(line, sizeof line, "%.*s", (int)(n < sizeof line ? n : sizeof line - 1), p);
		p += n + (q != NULL);
		while (*s == ' ')
			s++;
		if (in_thr || in_out) {
			char *colon;

			if (*s == ']') {
				in_thr = in_out = 0;
				continue;
			}
			if (sscanf(s, "\"%63[^\"]\"", name) != 1)
				goto bad;
			if (in_out) {
				if (d->nout == AP_DISP_NOUT || ap_disp_output_parse(name) != (int)d->nout)
					goto bad;
				d->nout++;
				continue;
			}
			if (d->nthresholds == AP_DISP_MAX_THRESHOLDS || !(colon = strstr(s, ": ")))
				goto bad;
			snprintf(name, sizeof name, "%.*s", (int)(colon - s - 1), s + 1);
			snprintf(line, sizeof line, "%s", colon + 2);
			if ((q = strrchr(line, '"')) != NULL)
				line[q - line] = '\0';
			if (ap_disp_threshold_parse(&d->threshold[d->nthresholds], name, line, &dd) != AP_OK)
				goto bad;
			d->nthresholds++;
			continue;
		}
		if (sscanf(s, "\"definition_hash\": \"%16[0-9a-f]\"", name) == 1)
			*hash = strtoull(name, NULL, 16), have |= 1;
		else if (strncmp(s, "\"samples\": ", 11) == 0)
			d->samples = (size_t)strtoull(s + 11, NULL, 10), have |= 2;
		else if (strncmp(s, "\"seed\": ", 8) == 0)
			d->seed = strtoull(s + 8, NULL, 10), have |= 4;
		else if (strncmp(s, "\"thresholds\": [", 15) == 0)
			in_thr = s[15] != ']';
		else if (strncmp(s, "\"outputs\": [", 12) == 0)
			in_out = s[12] != ']';
	}
	if (have == 7 && d->nout >= 1 && d->samples >= 1)
		return 0;
bad:
	return -1;
}

/* The value text of member line 's' ("  \"key\": value," -> "value"), into 'out'. */
static void member_value(const char *s, char *out, size_t size)
{
	const char *v = strstr(s, "\": ");
	size_t n;

	v = v ? v + 3 : s;
	n = strcspn(v, ",\n");
	if (n && v[0] == '"') /* a string: without its quotes */
		v++, n = n >= 2 ? n - 2 : 0;
	snprintf(out, size, "%.*s", (int)(n < size ? n : size - 1), v);
}

int ap_disp_export_definition_ini(FILE *f, const char *text, char *vehicle_name, size_t vsize)
{
	char line[512], key[64], val[256], name[64] = "", dist[32] = "", sd[64] = "", lo[64] = "", mode[64] = "",
	                                  hi[64] = "", method[32] = "", report[1024] = "";
	const char *p = text, *q;
	int in_inputs = 0, in_thr = 0, depth_obj = 0;

	fputs("[dispersion]\n", f);
	vehicle_name[0] = '\0';
	while (*p) {
		size_t n = (q = strchr(p, '\n')) ? (size_t)(q - p) : strlen(p);
		const char *t = line;

		snprintf(line, sizeof line, "%.*s", (int)(n < sizeof line ? n : sizeof line - 1), p);
		p += n + (q != NULL);
		while (*t == ' ')
			t++;
		if (sscanf(t, "\"%63[^\"]\"", key) != 1)
			key[0] = '\0';
		member_value(t, val, sizeof val);
		if (in_thr) {
			char *colon = strstr(val, ": ");

			if (*t == ']')
				in_thr = 0;
			else if (colon)
				fprintf(f, "threshold.%.*s = %s\n", (int)(colon - val), val, colon + 2);
			continue;
		}
		if (in_inputs) {
			if (*t == '{') {
				depth_obj = 1, name[0] = dist[0] = sd[0] = lo[0] = mode[0] = hi[0] = '\0';
			} else if (*t == '}') {
				if (!depth_obj || !name[0] || !dist[0])
					return -1;
				fprintf(f, "%s = %s", name, dist);
				if (sd[0])
					fprintf(f, " %s", sd);
				if (lo[0])
					fprintf(f, " %s", lo);
				if (mode[0])
					fprintf(f, " %s", mode);
				if (hi[0])
					fprintf(f, " %s", hi);
				fputc('\n', f);
				depth_obj = 0;
			} else if (*t == ']') {
				in_inputs = 0;
			} else if (strcmp(key, "name") == 0) {
				snprintf(name, sizeof name, "%s", val);
			} else if (strcmp(key, "distribution") == 0) {
				snprintf(dist, sizeof dist, "%s", val);
			} else if (strcmp(key, "sd") == 0) {
				snprintf(sd, sizeof sd, "%s", val);
			} else if (strcmp(key, "lo") == 0) {
				snprintf(lo, sizeof lo, "%s", val);
			} else if (strcmp(key, "mode") == 0) {
				snprintf(mode, sizeof mode, "%s", val);
			} else if (strcmp(key, "hi") == 0) {
				snprintf(hi, sizeof hi, "%s", val);
			}
			continue;
		}
		if (strcmp(key, "samples") == 0 || strcmp(key, "seed") == 0) {
			fprintf(f, "%s = %s\n", key, val);
		} else if (strcmp(key, "vehicle") == 0) {
			snprintf(vehicle_name, vsize, "%s", val);
		} else if (strcmp(key, "method") == 0) {
			snprintf(method, sizeof method, "%s", val);
		} else if ((strcmp(key, "payload_kg") == 0 || strcmp(key, "dt_s") == 0 || strcmp(key, "rtol") == 0 ||
		            strcmp(key, "atol") == 0) && strcmp(val, "null") != 0 && strlen(report) + 100 < sizeof report) {
			size_t len = strlen(report);

			snprintf(report + len, sizeof report - len, "%s = %s\n", key, val);
		} else if (strcmp(key, "inputs") == 0) {
			in_inputs = !strstr(t, "[]");
		} else if (strcmp(key, "thresholds") == 0) {
			in_thr = !strstr(t, "[]");
		}
	}
	if (!method[0] || !vehicle_name[0])
		return -1;
	fprintf(f, "\n[report]\nmethod = %s\n%s", method, report);
	return ferror(f) ? -1 : 0;
}

/* --- samples.jsonl ------------------------------------------------------------------ */

void ap_disp_export_sample_line(FILE *f, const struct ap_disp_def *d, const struct ap_disp_sample *s)
{
	size_t k;

	fprintf(f, "{\"sample\": %llu, \"inputs\": {", (unsigned long long)s->index);
	for (k = 0; k < d->ninputs; k++) {
		if (k)
			fputs(", ", f);
		put_jstr(f, d->input[k].name);
		fputs(": ", f);
		put_num(f, s->value[k]);
	}
	fputs("}", f);
	if (s->failed) {
		fputs(", \"error\": ", f);
		put_jstr(f, s->error);
		fputs(", \"reason\": ", f);
		put_jstr(f, s->reason);
	} else {
		fputs(", \"outputs\": {", f);
		for (k = 0; k < d->nout; k++) {
			if (k)
				fputs(", ", f);
			put_jstr(f, ap_disp_output_name(k));
			fputs(": ", f);
			put_num(f, s->out[k]);
		}
		fputs("}", f);
	}
	fputs("}\n", f);
}

int ap_disp_export_sample_parse(const char *line, size_t nout, uint64_t *index, double *out, int *failed,
                                char *reason, size_t rsize)
{
	const char *p, *q;
	char *end, key[64];
	size_t k, n = strlen(line);

	if (strncmp(line, "{\"sample\": ", 11) != 0 || n < 2 || line[n - 1] != '}')
		return -1;
	errno = 0;
	*index = strtoull(line + 11, &end, 10);
	if (errno || end == line + 11)
		return -1;
	if ((p = strstr(end, ", \"outputs\": {")) != NULL) {
		*failed = 0;
		p += 14;
		for (k = 0; k < nout; k++) {
			int len = snprintf(key, sizeof key, "\"%s\": ", ap_disp_output_name(k));

			if (strncmp(p, key, (size_t)len) != 0)
				return -1;
			p += len;
			if (strncmp(p, "null", 4) == 0) {
				out[k] = NAN;
				p += 4;
			} else {
				out[k] = strtod(p, &end);
				/* a JSON number, and a double: not strtod's NaN, inf or hex, nor 1e400 */
				if (end == p || !(*p == '-' || (*p >= '0' && *p <= '9')) || !isfinite(out[k]))
					return -1;
				p = end;
			}
			if (*p == ',' && p[1] == ' ')
				p += 2;
		}
		return strcmp(p, "}}") == 0 ? 0 : -1;
	}
	/* the last ", "reason": "": an error message before it may hold anything */
	for (p = NULL, q = end; (q = strstr(q, ", \"reason\": \"")) != NULL; q++)
		p = q;
	if (!p)
		return -1;
	*failed = 1;
	p += 13;
	for (k = 0; *p && *p != '"' && k + 1 < rsize; p++) {
		if (*p == '\\' && p[1])
			p++; /* our reasons hold no escapes but a quote or backslash */
		reason[k++] = *p;
	}
	reason[k] = '\0';
	for (k = 0; k < nout; k++)
		out[k] = NAN;
	return strcmp(p, "\"}") == 0 ? 0 : -1;
}

/* --- summary.json, sensitivity.json and the table -------------------------------------- */

/* 'text' (a JSON object at depth 0) as member 'key' of the object 'j' is writing at depth 1. */
static void raw_member(struct ap_json *j, const char *key, const char *text)
{
	const char *p;

	fputs(j->count[j->depth] ? ",\n  " : "\n  ", j->f);
	j->count[j->depth]++;
	fprintf(j->f, "\"%s\": ", key);
	for (p = text; *p; p++) {
		if (*p == '\n' && !p[1])
			break;
		fputc(*p, j->f);
		if (*p == '\n')
			fputs("  ", j->f);
	}
}

static void stat_json(struct ap_json *j, const char *key, const struct ap_disp_stat *st)
{
	static const char *const pname[AP_STATS_NP] = { "p1", "p5", "p50", "p95", "p99" };
	const struct ap_summary *s = &st->s;
	size_t i;

	ap_json_object(j, key);
	ap_json_uint(j, "n", s->n);
	ap_json_number(j, "mean", s->mean);
	ap_json_number(j, "sd", s->sd);
	ap_json_number(j, "min", s->min);
	ap_json_number(j, "max", s->max);
	ap_json_object(j, "percentiles");
	for (i = 0; i < AP_STATS_NP; i++) {
		ap_json_object(j, pname[i]);
		ap_json_number(j, "value", s->q[i]);
		ap_json_number(j, "ci95_lo", s->q_lo[i]);
		ap_json_number(j, "ci95_hi", s->q_hi[i]);
		ap_json_end(j, '}');
	}
	ap_json_end(j, '}');
	ap_json_object(j, "wilks95");
	ap_json_number(j, "p1_lower", st->wilks_p1_lo);
	ap_json_number(j, "p99_upper", st->wilks_p99_hi);
	ap_json_uint(j, "p1_rank", st->rank_p1);
	ap_json_number(j, "p5_lower", st->wilks_p5_lo);
	ap_json_number(j, "p95_upper", st->wilks_p95_hi);
	ap_json_uint(j, "p5_rank", st->rank_p5);
	ap_json_end(j, '}');
	ap_json_end(j, '}');
}

void ap_disp_export_summary_json(FILE *f, const struct ap_disp_export *e)
{
	const struct ap_disp_acc *a = e->acc;
	struct ap_json j;
	char buf[200];
	size_t k;

	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	raw_member(&j, "definition", e->echo);
	if (e->shard_n > 1) {
		snprintf(buf, sizeof buf, "%u/%u", e->shard_k, e->shard_n);
		ap_json_string(&j, "shard", buf);
	}
	ap_json_uint(&j, "samples", a->n);
	ap_json_uint(&j, "bootstrap_resamples", a->spilled ? 0 : ap_disp_boot_count(a->n));
	if (a->spilled)
		ap_json_string(&j, "bootstrap_method", AP_DISP_EXACT_BOOT);
	ap_json_object(&j, "failed");
	ap_json_uint(&j, "count", a->failed);
	ap_json_object(&j, "reasons");
	for (k = 0; k < a->nreasons; k++)
		ap_json_uint(&j, a->reason[k], a->reason_count[k]);
	ap_json_end(&j, '}');
	ap_json_end(&j, '}');
	if (e->def->have_stop) {
		ap_json_object(&j, "stop");
		ap_json_string(&j, "rule", e->def->stop_text);
		if (a->n < e->def->samples)
			ap_json_uint(&j, "stopped_at", a->n);
		else
			ap_json_number(&j, "stopped_at", NAN);
		ap_json_end(&j, '}');
	}
	ap_json_object(&j, "outputs");
	for (k = 0; k < a->nout; k++)
		stat_json(&j, ap_disp_output_name(k), &e->st[k]);
	ap_json_end(&j, '}');
	ap_json_object(&j, "thresholds");
	for (k = 0; k < a->nthresholds; k++) {
		const struct ap_disp_thr_stat *t = &e->ts[k];

		ap_json_object(&j, e->def->threshold[k].name);
		ap_disp_export_threshold_text(buf, sizeof buf, &e->def->threshold[k]);
		ap_json_string(&j, "test", buf);
		ap_json_uint(&j, "meet", t->meet);
		ap_json_uint(&j, "n", t->n);
		ap_json_number(&j, "p", t->p);
		ap_json_number(&j, "wilson95_lo", t->wilson_lo);
		ap_json_number(&j, "wilson95_hi", t->wilson_hi);
		ap_json_number(&j, "clopper_pearson95_lo", t->cp_lo);
		ap_json_number(&j, "clopper_pearson95_hi", t->cp_hi);
		ap_json_end(&j, '}');
	}
	ap_json_end(&j, '}');
	ap_json_end(&j, '}');
	fputc('\n', f);
}

void ap_disp_export_sensitivity_json(FILE *f, const struct ap_disp_export *e)
{
	const struct ap_disp_src *o = e->src;
	struct ap_json j;
	size_t k, i;

	ap_json_init(&j, f);
	ap_json_object(&j, NULL);
	ap_json_string(&j, "method", "standardized regression coefficients: least squares of each output on all the "
	                             "inputs at once, slopes times sd(input) / sd(output)");
	ap_json_object(&j, "outputs");
	for (k = 0; k < o->nout; k++) {
		ap_json_object(&j, ap_disp_output_name(k));
		ap_json_number(&j, "r2", o->r2[k]);
		ap_json_object(&j, "src");
		for (i = 0; i < o->nin; i++)
			ap_json_number(&j, e->def->input[i].name, o->src[k][i]);
		ap_json_end(&j, '}');
		ap_json_end(&j, '}');
	}
	ap_json_end(&j, '}');
	ap_json_end(&j, '}');
	fputc('\n', f);
}

void ap_disp_export_table(FILE *f, const struct ap_disp_export *e)
{
	const struct ap_disp_acc *a = e->acc;
	const struct ap_disp_src *src = e->src;
	size_t k;

	fprintf(f, "Dispersion: %zu samples (%zu failed), seed %llu\n", a->n, a->failed,
	        (unsigned long long)e->def->seed);
	fprintf(f, " %-22s %13s %12s %13s %-27s %13s %13s %s\n", "output", "mean", "sd", "P5", " [95 % interval]", "P50",
	        "P95", " [95 % interval]");
	for (k = 0; k < a->nout; k++) {
		const struct ap_summary *s = &e->st[k].s;
		char p5[64], p95[64];

		snprintf(p5, sizeof p5, " [%.6g, %.6g]", s->q_lo[1], s->q_hi[1]);
		snprintf(p95, sizeof p95, " [%.6g, %.6g]", s->q_lo[3], s->q_hi[3]);
		fprintf(f, " %-22s %13.6g %12.4g %13.6g %-27s %13.6g %13.6g %s\n", ap_disp_output_name(k), s->mean, s->sd,
		        s->q[1], p5, s->q[2], s->q[3], p95);
	}
	for (k = 0; k < a->nreasons; k++)
		fprintf(f, " failed: %zu %s\n", a->reason_count[k], a->reason[k]);
	if (e->def->have_stop) {
		const struct ap_summary *s = &e->st[e->def->stop_output].s;
		double w = s->q_hi[e->def->stop_p] - s->q_lo[e->def->stop_p];

		double pc = 100 * ap_stats_p[e->def->stop_p];
		const char *name = ap_disp_output_name((size_t)e->def->stop_output);

		if (a->n < e->def->samples)
			fprintf(f, " stopped at %zu of %zu samples (stop = %s): the 95 %% interval of P%g of %s is %.6g wide\n",
			        a->n, e->def->samples, e->def->stop_text, pc, name, w);
		else
			fprintf(f, " not stopped (stop = %s): the 95 %% interval of P%g of %s is %.6g wide after all %zu samples\n",
			        e->def->stop_text, pc, name, w, a->n);
	}
	for (k = 0; k < a->nthresholds; k++) {
		const struct ap_disp_thr_stat *t = &e->ts[k];
		char test[160];

		ap_disp_export_threshold_text(test, sizeof test, &e->def->threshold[k]);
		fprintf(f,
		        " threshold %s (%s): %zu of %zu, p = %.4f (Wilson 95 %%: %.4f to %.4f; Clopper-Pearson: %.4f to %.4f)\n",
		        e->def->threshold[k].name, test, t->meet, t->n, t->p, t->wilson_lo, t->wilson_hi, t->cp_lo, t->cp_hi);
	}
	if (src && src->nin > 0) { /* the apogee's SRCs, largest first */
		size_t order[AP_DISP_MAX_INPUTS], ia, ib;

		for (ia = 0; ia < src->nin; ia++)
			order[ia] = ia;
		for (ia = 0; ia < src->nin; ia++)
			for (ib = ia + 1; ib < src->nin; ib++)
				if (fabs(src->src[0][order[ib]]) > fabs(src->src[0][order[ia]])) {
					size_t t = order[ia];

					order[ia] = order[ib], order[ib] = t;
				}
		fprintf(f, " standardized regression coefficients of %s (R^2 %.4f):", ap_disp_output_name(0), src->r2[0]);
		for (ia = 0; ia < src->nin; ia++)
			fprintf(f, "%s %s %+.3f", ia ? "," : "", e->def->input[order[ia]].name, src->src[0][order[ia]]);
		fprintf(f, "\n");
	}
}

/* An output's axis label and display scale. */
static void output_label(size_t k, const char **label, double *scale)
{
	static const struct { const char *label; double scale; } l[AP_DISP_NOUT] = {
		{ "Apogee (km)", 1e-3 }, { "Apogee time (s)", 1 }, { "Max q, ascent (kPa)", 1e-3 },
		{ "Max acceleration, ascent (g0)", 1 }, { "Impact time (s)", 1 }, { "Impact downrange (km)", 1e-3 },
		{ "Impact latitude (deg)", 1 }, { "Impact longitude (deg)", 1 }, { "Perigee (km)", 1e-3 },
	};

	*label = l[k].label, *scale = l[k].scale;
}

enum ap_status ap_disp_export_page(const char *dir, const struct ap_disp_export *e, const char *software,
                                   struct ap_diag *diag)
{
	const struct ap_disp_def *def = e->def;
	const struct ap_disp_acc *acc = e->acc;
	struct ap_disp_series out[AP_DISP_NOUT], inp[AP_DISP_MAX_INPUTS];
	static const char *const head[6] = { "output", "mean", "sd", "P5 [95 % interval]", "P50", "P95 [95 % interval]" };
	char (*cells)[64] = NULL, title[160];
	const char **rows = NULL;
	double *iv = NULL, values[AP_DISP_MAX_INPUTS], conv[AP_DISP_CONV_COLS * (AP_DISP_CONV_STEPS + 1)];
	static const double pc[3] = { 0.05, 0.50, 0.95 };
	size_t counts[AP_DISP_CONV_STEPS + 1], nconv = 0;
	struct ap_disp_data dd;
	size_t i, k, n = acc->spilled ? acc->mem : acc->n, nout = acc->nout, nin = def->ninputs;
	enum ap_status st;

	if (!(iv = malloc((nin ? nin : 1) * (n ? n : 1) * sizeof *iv)) || !(cells = malloc(nout * 6 * sizeof *cells)) ||
	    !(rows = malloc(nout * 6 * sizeof *rows))) {
		st = ap_diag_set(diag, AP_ENOMEM, "out of memory for the dispersion's page");
		goto out;
	}
	for (i = 0; i < n; i++) {
		ap_disp_sample_values(def, i, values);
		for (k = 0; k < nin; k++)
			iv[k * n + i] = values[k];
	}
	for (k = 0; k < nout; k++) {
		const struct ap_disp_stat *s = &e->st[k];
		double sc;

		output_label(k, &out[k].label, &sc);
		out[k] = (struct ap_disp_series){ ap_disp_output_name(k), out[k].label, sc, acc->x[k],
		                                  e->nominal ? e->nominal[k] : NAN };
		snprintf(cells[k * 6], 64, "%s", ap_disp_output_name(k));
		snprintf(cells[k * 6 + 1], 64, "%.6g", s->s.mean);
		snprintf(cells[k * 6 + 2], 64, "%.4g", s->s.sd);
		snprintf(cells[k * 6 + 3], 64, "%.6g [%.6g, %.6g]", s->s.q[1], s->s.q_lo[1], s->s.q_hi[1]);
		snprintf(cells[k * 6 + 4], 64, "%.6g", s->s.q[2]);
		snprintf(cells[k * 6 + 5], 64, "%.6g [%.6g, %.6g]", s->s.q[3], s->s.q_lo[3], s->s.q_hi[3]);
	}
	for (k = 0; k < nout * 6; k++)
		rows[k] = cells[k];
	for (k = 0; k < nin; k++)
		inp[k] = (struct ap_disp_series){ def->input[k].name, def->input[k].name, 1, iv + k * n, def->input[k].nominal };
	if (acc->spilled) { /* the figures draw the first samples; the convergence is over all */
		size_t nk = ap_disp_conv_counts(acc->n, counts);

		for (i = 0; i < nk; i++, nconv++) {
			conv[AP_DISP_CONV_COLS * i] = (double)counts[i];
			if ((st = ap_disp_acc_quantiles(acc, 0, counts[i], pc, 3, conv + AP_DISP_CONV_COLS * i + 1, diag)) !=
			    AP_OK)
				goto out;
		}
	}
	snprintf(title, sizeof title, "Dispersion (%zu samples, seed %llu)", acc->n, (unsigned long long)def->seed);
	dd = (struct ap_disp_data){ n, out, nout, inp, nin,
		                    nout > AP_DISP_LATITUDE ? acc->x[AP_DISP_LATITUDE] : NULL,
		                    nout > AP_DISP_LONGITUDE ? acc->x[AP_DISP_LONGITUDE] : NULL, NAN, NAN, title,
		                    acc->spilled ? acc->n : 0, nconv ? conv : NULL, nconv,
		                    acc->spilled ? "The percentiles' 95 % intervals are the 2.5 % and 97.5 % points of the "
		                                   "exact bootstrap distribution of the order statistic nearest each "
		                                   "percentile (no resampling: the run has more samples than the summary "
		                                   "keeps in memory)." : NULL };
	st = ap_disp_page_write(dir, &dd, head, rows, nout, 6, e->tornado, e->ntornado, software, diag);
out:
	free(iv), free(cells), free(rows);
	return st;
}

static void summary_writer(FILE *f, const void *arg)
{
	ap_disp_export_summary_json(f, arg);
}

static void sensitivity_writer(FILE *f, const void *arg)
{
	ap_disp_export_sensitivity_json(f, arg);
}

enum ap_status ap_disp_export_folder(const char *dir, const struct ap_disp_export *e, const char *software,
                                     struct ap_diag *diag)
{
	enum ap_status st;

	if ((st = ap_report_write_file(dir, "summary.json", summary_writer, e, diag)) != AP_OK || e->shard_n > 1)
		return st;
	if (e->acc->n > 0 && (st = ap_disp_export_page(dir, e, software, diag)) != AP_OK)
		return st;
	if (e->src)
		st = ap_report_write_file(dir, "sensitivity.json", sensitivity_writer, e, diag);
	return st;
}
