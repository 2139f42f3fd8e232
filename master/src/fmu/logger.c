/* The fmi2CallbackLogger of fmu-master.
 *
 * The FMI 2.0 logger is variadic (`message` is a printf format with its arguments), and stable Rust
 * cannot define a variadic function, so this shim expands the message with vsnprintf and hands the
 * finished text to a Rust sink. The componentEnvironment the master passes to fmi2Instantiate begins
 * with a pointer to that sink (see callbacks.rs, struct InstanceEnvironment), so no global state and
 * no link-time symbol from Rust is needed. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmu_master_sink)(void *environment, const char *instance, int status,
                                const char *category, const char *message);

typedef struct {
    fmu_master_sink sink; /* first field of the Rust InstanceEnvironment (repr(C)) */
} fmu_master_environment_head;

void fmu_master_logger(void *environment, const char *instance, int status, const char *category,
                       const char *message, ...) {
    char stack_buffer[1024];
    va_list arguments;
    va_list second_pass;
    int length;

    if (environment == NULL) {
        /* An FMU that drops the componentEnvironment: still show the message, unexpanded. */
        fprintf(stderr, "[%s] status %d, category %s: %s (componentEnvironment was NULL)\n",
                instance ? instance : "?", status, category ? category : "", message ? message : "");
        return;
    }
    fmu_master_sink sink = ((fmu_master_environment_head *)environment)->sink;
    if (message == NULL) {
        sink(environment, instance, status, category, NULL);
        return;
    }
    va_start(arguments, message);
    va_copy(second_pass, arguments);
    length = vsnprintf(stack_buffer, sizeof stack_buffer, message, arguments);
    va_end(arguments);
    if (length < 0) {
        /* The format itself is broken: pass it on unexpanded rather than lose it. */
        sink(environment, instance, status, category, message);
    } else if ((size_t)length < sizeof stack_buffer) {
        sink(environment, instance, status, category, stack_buffer);
    } else {
        char *heap_buffer = malloc((size_t)length + 1);
        if (heap_buffer != NULL) {
            vsnprintf(heap_buffer, (size_t)length + 1, message, second_pass);
            sink(environment, instance, status, category, heap_buffer);
            free(heap_buffer);
        } else {
            sink(environment, instance, status, category, stack_buffer); /* truncated, but not lost */
        }
    }
    va_end(second_pass);
}
