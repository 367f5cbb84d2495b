/* ARM semihosting on M-profile: the operation in r0, its argument in r1,
   then bkpt 0xAB. With IRKGEN_HOSTED: stdout and exit() instead. */
#include "semihost.h"

#ifdef IRKGEN_HOSTED
#include <stdio.h>
#include <stdlib.h>

void semihost_write(const char* text)
{
    fputs(text, stdout);
}

void semihost_exit(int status)
{
    fflush(stdout);
    exit(status);
}
#else
#define SYS_WRITE0 0x04
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026UL

static unsigned long semihost_call(unsigned long op, const void* arg)
{
    register unsigned long r0 __asm__("r0") = op;
    register const void* r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write(const char* text)
{
    (void)semihost_call(SYS_WRITE0, text);
}

void semihost_exit(int status)
{
    unsigned long block[2];
    block[0] = ADP_STOPPED_APPLICATION_EXIT;
    block[1] = (unsigned long)status;
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    for (;;) {
    }
}
#endif

static char* put_hex(char* out, unsigned long v)
{
    static const char digits[] = "0123456789abcdef";
    int shift;
    for (shift = 28; shift >= 0; shift -= 4) *out++ = digits[(v >> shift) & 0xfUL];
    return out;
}

/* " <8 hex digits>" */
static void write_word(unsigned long word)
{
    char line[16];
    line[0] = ' ';
    *put_hex(line + 1, word) = '\0';
    semihost_write(line);
}

void semihost_write_hex32(const char* label, const unsigned long* words, int count)
{
    int i;
    semihost_write(label);
    for (i = 0; i < count; ++i) write_word(words[i]);
    semihost_write("\n");
}

void semihost_write_words(const char* label, const void* data, int bytes)
{
    const unsigned char* b = (const unsigned char*)data;
    int w, i;
    semihost_write(label);
    for (w = 0; w + 4 <= bytes; w += 4) {
        unsigned long word = 0;
        for (i = 3; i >= 0; --i) word = (word << 8) | b[w + i];
        write_word(word);
    }
    semihost_write("\n");
}

void semihost_write_count(const char* label, unsigned long value)
{
    char digits[16];
    int n = 15;
    digits[n] = '\0';
    do {
        digits[--n] = (char)('0' + (int)(value % 10UL));
        value /= 10UL;
    } while (value != 0 && n > 0);
    semihost_write(label);
    semihost_write(" ");
    semihost_write(digits + n);
    semihost_write("\n");
}
