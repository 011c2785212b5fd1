/* inifile.h: INI files through inih, with the line number of every key handed to the
 * handler so that errors found while interpreting a value read "file:line: ...". */
#ifndef AP_INIFILE_H
#define AP_INIFILE_H

#include "status.h"

/* Called for each key; returns AP_OK to go on. On any other status the handler has put
 * the message (without the "file:line: " prefix) in 'diag' and parsing stops. */
typedef enum ap_status (*ap_ini_handler)(void *user, const char *section, const char *key,
                                         const char *value, int line, struct ap_diag *diag);

/* Parse 'path'. Returns AP_OK, the handler's status, or AP_EDATA for a file that cannot
 * be opened or a line that is neither "key = value", "[section]" nor a comment.
 * The file must be a regular file of at most AP_TEXT_MAX_FILE bytes of UTF-8 text (see
 * text.h). What inih would take silently is AP_EDATA too: a section or a key given twice
 * in one section (keys compared without case; both lines named), an indented line after
 * a key (inih's continuation line), a line longer than inih's buffer (198 bytes in
 * Debian's build) and a section name longer than 49 bytes (inih would cut it).
 * Every message carries "path:line: " (or "path: " for the file as a whole). */
enum ap_status ap_ini_parse(const char *path, ap_ini_handler handler, void *user,
                            struct ap_diag *diag);

#endif
