/* requirements.h: a report definition's [requirements]: one line per requirement,
 * "ID = KEY OP LIMIT [UNIT] [at STATISTIC]" (R-001 = apogee_m >= 1000 km), and their
 * evaluation against the report's own numbers (the keys of data/summary.json, handed in by
 * the caller) and, for a statistic, the report's dispersion. Parsing and evaluation only:
 * the report layer lays the results out. */
#ifndef AP_REQUIREMENTS_H
#define AP_REQUIREMENTS_H

#include <stddef.h>

#include "status.h"

#define AP_REQ_MAX 64
#define AP_REQ_ID 32
#define AP_REQ_KEY 96
#define AP_REQ_TEXT 192

enum ap_req_op { AP_REQ_GE, AP_REQ_LE, AP_REQ_GT, AP_REQ_LT };

struct ap_req {
	char id[AP_REQ_ID];        /* "R-001" */
	char key[AP_REQ_KEY];      /* a summary.json path: "apogee_m", "stage_dv_mps[2]", "burnout[0].t_s" */
	enum ap_req_op op;
	double limit;              /* in the key's own unit (its suffix: _m, _s, _pa ...) */
	char limit_text[64];       /* the limit as written, with its unit: "1000 km", "60e3" */
	char stat[8];              /* "" (the reference flight's value) or "mean", "sd", "P5", "min" ... */
	char text[AP_REQ_TEXT];    /* the ID.text line, or the requirement written out */
	int line;                  /* of the requirement in the definition */
	int text_line;             /* of its ID.text line (0: none) */
};

struct ap_req_set {
	struct ap_req req[AP_REQ_MAX];
	size_t n;
	/* ID.text lines read before their requirement, attached by ap_req_set_finish */
	struct ap_req_pending {
		char id[AP_REQ_ID], text[AP_REQ_TEXT];
		int line;
	} pend[AP_REQ_MAX];
	size_t npend;
};

/* The comparison as written: ">=", "<=", ">" or "<". */
const char *ap_req_op_text(enum ap_req_op op);

/* One line of [requirements]: 'key' is an id ("R-001") or an id's text ("R-001.text").
 * Returns AP_OK or AP_EDATA with the message (no "file:line: ", the INI reader adds it)
 * naming the value and what would be valid: a bad id, a bad comparison, a limit that is
 * not a number, a unit of another dimension than the key's, an unknown statistic, a
 * statistic of a key the dispersion does not report, a repeated id. The key itself is
 * checked by ap_req_evaluate, against the report's numbers. */
enum ap_status ap_req_parse_line(struct ap_req_set *s, const char *key, const char *value, int line,
                                 struct ap_diag *diag);

/* After the last line: attach the texts read before their requirement and give the others
 * their default text (the requirement written out). A text without its requirement is
 * AP_EDATA "path:line: ...". */
enum ap_status ap_req_set_finish(struct ap_req_set *s, const char *path, struct ap_diag *diag);

/* The dimension of 'key' from its unit suffix ("a length" for _m ...) and the units a
 * limit may be written in ("m or km"), or NULL for a key without a unit (a Mach number,
 * a count): then a limit takes no unit. */
const char *ap_req_key_dimension(const char *key, const char **units);

/* The reports' numbers a requirement is read from: every scalar of summary.json by its
 * path, a number, null (an event the flight did not reach) or something else (text, a
 * flag). */
enum ap_req_kind { AP_REQ_NUMBER, AP_REQ_NULL, AP_REQ_OTHER };

struct ap_req_value {
	const char *key;
	double x;                  /* AP_REQ_NUMBER */
	enum ap_req_kind kind;
};

/* A statistic 'stat' of dispersion output 'key' into '*x': 0, or -1 when the report ran
 * no dispersion (ap_campaign_disp_value). */
typedef int (*ap_req_stat_fn)(void *user, const char *key, const char *stat, double *x);

enum ap_req_verdict { AP_REQ_PASS, AP_REQ_FAIL, AP_REQ_NOT_EVALUATED };

struct ap_req_result {
	enum ap_req_verdict verdict;
	double achieved;           /* the key's unit; NAN when there is none */
	double margin;             /* signed: positive is margin to spare (achieved - limit for >=) */
	double margin_pct;         /* margin / |limit| x 100; NAN for a zero limit */
	char note[160];            /* "" or why there is no value ("not evaluated: the report ran no dispersion") */
};

struct ap_req_eval {
	struct ap_req_result r[AP_REQ_MAX];
	size_t n, npass, nfail, nnot;  /* nnot: not evaluated (counted as failures by the exit status) */
};

/* Evaluate every requirement of 's' against 'v' ('nv' values) and, for a statistic, through
 * 'stat' ('user' its argument; may be NULL: no dispersion). A requirement whose value is
 * null (not reached) fails; a statistic the report has no dispersion for is not
 * evaluated. A key that is not among 'v', or is not a number, is AP_EDATA "path:line: ..."
 * naming the closest keys. */
enum ap_status ap_req_evaluate(const struct ap_req_set *s, const struct ap_req_value *v, size_t nv,
                               ap_req_stat_fn stat, void *user, const char *path, struct ap_req_eval *ev,
                               struct ap_diag *diag);

/* 1 when every requirement passed (also when there are none). */
int ap_req_all_pass(const struct ap_req_eval *ev);

#endif
