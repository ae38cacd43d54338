/* The FMI 2.0 fmi2CallbackLogger for the regenblend-fmu tests.
 *
 * The logger is variadic (`message` is a printf format), which stable Rust cannot define,
 * so this shim formats the message with vsnprintf and hands the finished text to the Rust
 * recorder `rb_test_record` (src/lib.rs). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void rb_test_record(void *env, const char *instance, int status, const char *category,
                    const char *text);

void rb_test_logger(void *env, const char *instance, int status, const char *category,
                    const char *message, ...) {
    va_list args, again;
    va_start(args, message);
    va_copy(again, args);
    int n = message ? vsnprintf(NULL, 0, message, args) : -1;
    va_end(args);
    if (n < 0) {
        va_end(again);
        rb_test_record(env, instance, status, category, "<unformattable message>");
        return;
    }
    char *text = malloc((size_t)n + 1);
    if (!text) {
        va_end(again);
        rb_test_record(env, instance, status, category, "<out of memory formatting a message>");
        return;
    }
    vsnprintf(text, (size_t)n + 1, message, again);
    va_end(again);
    rb_test_record(env, instance, status, category, text);
    free(text);
}
