/* QEMU TCG plugin: counts the guest instructions executed between the first
   instruction of a begin marker and the first instruction of an end marker,
   per region, with a histogram of mnemonics.
     -plugin insn_count.so,begin=0xADDR,end=0xADDR,out=FILE
   Writes, for region k (in execution order):
     region k instructions N
     region k mnemonic NAME COUNT      (one line per mnemonic)
   QEMU 7.2 ships no plugin header, so the few API functions used are declared
   here, as in qemu-plugin.h of plugin API version 1. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void* userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);

void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb* tb, size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn* insn);
char* qemu_plugin_insn_disas(const struct qemu_plugin_insn* insn);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn* insn, qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void* userdata);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

#define MAX_MNEMONICS 512
#define MAX_REGIONS 1024  /* the NMPC example marks 4 phases of 80 real-time iterations */

static uint64_t begin_addr, end_addr;
static char out_path[1024];
static char mnemonics[MAX_MNEMONICS][24];
static int n_mnemonics;
static uint64_t counts[MAX_REGIONS][MAX_MNEMONICS];
static int region = -1;   /* index of the open region, or -1 */
static int n_regions;

/* Words a register list "{r4, r5, lr}", "{s16-s19}" or "{d8-d9}" moves (a
   d register is two). */
static int register_words(const char* text)
{
    int words = 0;
    const char* p = strchr(text, '{');
    while (p && *p != '}') {
        int first, last, count = 1;
        char kind;
        ++p;
        while (*p == ' ') ++p;
        kind = *p;
        if (sscanf(p, "%*[a-z]%d-%*[a-z]%d", &first, &last) == 2 && last >= first) count = last - first + 1;
        words += kind == 'd' ? 2 * count : count;
        p = strpbrk(p, ",}");
    }
    return words;
}

/* "vmul.f32 s0, s1, s2" -> "vmul.f32"; the .w/.n width qualifier is dropped.
   Multiple loads and stores get the words they move: "vldmia/1", "push/4"
   (qemu/cycles.py charges them 1 + N cycles). */
static int intern_mnemonic(const char* disas)
{
    char name[24];
    size_t n = 0;
    int i;
    while (*disas == ' ') ++disas;
    while (disas[n] && disas[n] != ' ' && disas[n] != '\t' && n < 15) {
        name[n] = disas[n];
        ++n;
    }
    name[n] = '\0';
    if (n > 2 && (strcmp(name + n - 2, ".w") == 0 || strcmp(name + n - 2, ".n") == 0)) name[n - 2] = '\0';
    if (strncmp(name, "ldm", 3) == 0 || strncmp(name, "stm", 3) == 0 || strcmp(name, "push") == 0 ||
        strcmp(name, "pop") == 0 || strncmp(name, "vldm", 4) == 0 || strncmp(name, "vstm", 4) == 0 ||
        strcmp(name, "vpush") == 0 || strcmp(name, "vpop") == 0) {
        const int words = register_words(disas + n);
        if (words > 0) sprintf(name + strlen(name), "/%d", words < 99 ? words : 99);
    }
    for (i = 0; i < n_mnemonics; ++i)
        if (strcmp(mnemonics[i], name) == 0) return i;
    if (n_mnemonics == MAX_MNEMONICS) return MAX_MNEMONICS - 1;
    strcpy(mnemonics[n_mnemonics], name);
    return n_mnemonics++;
}

struct insn_info {
    uint64_t addr;
    int mnemonic;
};

/* One record per guest address, kept for the whole run (retranslation of a
   block finds the same record): open addressing over a fixed table. */
#define TABLE_SIZE (1 << 20)
static struct insn_info table[TABLE_SIZE];
static int table_used[TABLE_SIZE];

static struct insn_info* record(uint64_t addr, const char* disas)
{
    size_t h = (size_t)(addr * 0x9E3779B97F4A7C15ULL >> 44) & (TABLE_SIZE - 1);
    while (table_used[h] && table[h].addr != addr) h = (h + 1) & (TABLE_SIZE - 1);
    if (!table_used[h]) {
        table_used[h] = 1;
        table[h].addr = addr;
        table[h].mnemonic = intern_mnemonic(disas);
    }
    return &table[h];
}

static void on_exec(unsigned int vcpu, void* data)
{
    const struct insn_info* info = data;
    (void)vcpu;
    if (info->addr == begin_addr && region < 0 && n_regions < MAX_REGIONS) region = n_regions++;
    if (info->addr == end_addr) region = -1;
    if (region >= 0) ++counts[region][info->mnemonic];
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb* tb)
{
    size_t i, n = qemu_plugin_tb_n_insns(tb);
    (void)id;
    for (i = 0; i < n; ++i) {
        struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
        char* text = qemu_plugin_insn_disas(insn);
        struct insn_info* info = record(qemu_plugin_insn_vaddr(insn) & ~(uint64_t)1, text ? text : "?");
        free(text);
        qemu_plugin_register_vcpu_insn_exec_cb(insn, on_exec, QEMU_PLUGIN_CB_NO_REGS, info);
    }
}

static void write_counts(qemu_plugin_id_t id, void* data)
{
    FILE* out = fopen(out_path, "w");
    int r, m;
    (void)id;
    (void)data;
    if (!out) return;
    for (r = 0; r < n_regions; ++r) {
        uint64_t total = 0;
        for (m = 0; m < n_mnemonics; ++m) total += counts[r][m];
        fprintf(out, "region %d instructions %llu\n", r, (unsigned long long)total);
        for (m = 0; m < n_mnemonics; ++m)
            if (counts[r][m]) fprintf(out, "region %d mnemonic %s %llu\n", r, mnemonics[m], (unsigned long long)counts[r][m]);
    }
    fclose(out);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const void* info, int argc,
                                                              char** argv)
{
    int i;
    (void)info;
    for (i = 0; i < argc; ++i) {
        if (strncmp(argv[i], "begin=", 6) == 0) begin_addr = strtoull(argv[i] + 6, NULL, 0) & ~(uint64_t)1;
        else if (strncmp(argv[i], "end=", 4) == 0) end_addr = strtoull(argv[i] + 4, NULL, 0) & ~(uint64_t)1;
        else if (strncmp(argv[i], "out=", 4) == 0) snprintf(out_path, sizeof out_path, "%s", argv[i] + 4);
        else {
            fprintf(stderr, "insn_count: unknown argument %s\n", argv[i]);
            return -1;
        }
    }
    if (!begin_addr || !end_addr || !out_path[0]) {
        fprintf(stderr, "insn_count: needs begin=, end= and out=\n");
        return -1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
    qemu_plugin_register_atexit_cb(id, write_counts, NULL);
    return 0;
}
