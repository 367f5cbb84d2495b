/* Semihosting I/O for the test firmware (ARM semihosting, bkpt 0xAB): text
   out through the debugger or QEMU, and an exit status QEMU returns. Built
   with IRKGEN_HOSTED, the same functions write to stdout and exit, so a test
   program runs natively with the firmware's output format. */
#ifndef IRKGEN_SEMIHOST_H
#define IRKGEN_SEMIHOST_H

/* Writes a NUL-terminated string (SYS_WRITE0). */
void semihost_write(const char* text);
/* Writes label, then the hexadecimal bits of each value (exact, no printf). */
void semihost_write_hex32(const char* label, const unsigned long* words, int count);
/* Writes label, then the bytes as 32-bit hexadecimal words, each word's
   bytes in little-endian order (the targets' and the host's): a double is
   two words, low word first. bytes is a multiple of 4. */
void semihost_write_words(const char* label, const void* data, int bytes);
/* Writes "label <decimal>\n". */
void semihost_write_count(const char* label, unsigned long value);
/* Ends the program with an exit status (SYS_EXIT_EXTENDED); does not return. */
void semihost_exit(int status);

#endif
