/*
 * fuzz_upstream_modal.c - libFuzzer target for the programs' readers of modal files (kind modes / interp) and
 * what they pair with them: what interp, eom, loads, dublat and flexstab do with the matrices once fl_matfile.c
 * has read the file (docs/robustness.md section 1).
 *
 * Input (fuzz_upstream_files in fuzz_common.h): a control byte, a modal file, optionally a second file (the
 * equations of motion for loads, the aerodynamic file for eom), which starts at the first magic number after
 * the first file's start. Control bit 0: recompute the checksums of both files (fuzz_fix_crcs).
 * The deck is fixed: cases/bah/bah.bdf (BAH wing, 24 boxes, EOM cards, loads cards), read once from the
 * repository top (run-fuzz.sh runs there), so that a modal file of that wing gets as far as the programs take
 * it. Readers, each on the same file:
 *   interp    interp_struct_read_modes (modes files): grids, modes, MHH/KHH, FREQ, MGG
 *   loads     loads_check_modal_kind, loads_model_build; with a second file loads_read_eom (flight condition
 *             and the coordinates of the equations checked against the modal file's)
 *   eom       eom_check_modal_kind, eom_coords_read, eom_boxmodes_read (PHIKD/PHIKC/PHIKS or PHIJ); with a
 *             second file eom_check_aero_kind, eom_aero_klist of QHH and AJJ with their coordinates and boxes
 *             checked at every k (eom_check_coord_labels, fl_aerobox_check_labels), and eom_force_points (SKJ,
 *             D2JK of the aerodynamic file)
 *   dublat    dublat_modes_from_interp (PHIKD, PHIKC, PHIKS) or dublat_modes_from_matrix (PHIJ)
 *   flexstab  fs_modes_from_interp (PHIKD, PHIKC, PHIKS, KHH, MHH)
 * Invariants beyond the sanitizers: a refusal has a documented exit code (never "internal error") and a
 * message; an acceptance has consistent sizes (modes at every box of the deck, n x n generalized matrices),
 * labels (unique grid ids and mode numbers that their look-ups find, coordinate labels), finite values.
 */
#include "fuzz_common.h"

#include <complex.h>
#include <math.h>

#include "../../dublat/input.h"
#include "../../eom/eom.h"
#include "../../flexstab/elastic.h"
#include "../../interp/interp_struct.h"
#include "fuzz_interp_struct.h"
#include "../../loads/loads.h"

#define FUZZ_DECK "cases/bah/bah.bdf"

typedef struct fixed {
    fl_deck *deck;
    fl_model *model;
    fl_aerobox_set *boxes;
    eom_setup setup;
    eom_cond cond;
} fixed;

/* The deck, its model, boxes and eom setup, read once; a failure is a broken harness (abort). */
static const fixed *fixed_deck(void)
{
    static fixed f;
    static bool done;
    if (done)
        return &f;
    fl_ctx ctx;
    fl_ctx_init(&ctx, "fuzz_upstream_modal");
    if (fl_deck_read(&ctx, FUZZ_DECK, &f.deck) || fl_model_read(&ctx, f.deck, &f.model) ||
        fl_aerobox_build(&ctx, f.deck, f.model, &f.boxes) || eom_setup_read(&ctx, f.deck, f.model, &f.setup, &f.cond)) {
        fprintf(stderr, "fuzz_upstream_modal: cannot read %s (run from the repository top)\n", FUZZ_DECK);
        abort();
    }
    fl_ctx_done(&ctx);
    done = true;
    return &f;
}

static bool finite_real(const double *a, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(a[i]))
            return false;
    return true;
}

static bool finite_complex(const double complex *a, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(creal(a[i])) || !isfinite(cimag(a[i])))
            return false;
    return true;
}

static void check_refusal(fl_ctx *ctx, int r)
{
    fuzz_check_failure(ctx, r);
    fl_ctx_done(ctx);
}

static void run_interp(const fixed *fx, const char *path)
{
    fl_ctx ctx;
    fuzz_ctx(&ctx, "interp");
    interp_struct *s = NULL;
    int r = interp_struct_read_modes(&ctx, path, NULL, fx->model, NULL, &s);
    if (r) {
        FUZZ_CHECK(s == NULL);
        check_refusal(&ctx, r);
        return;
    }
    fl_ctx_done(&ctx);
    fuzz_check_interp_struct(s);
    FUZZ_CHECK(finite_real(s->freq, s->nmode));
    FUZZ_CHECK(!s->mhh || finite_real(s->mhh, s->nmode * s->nmode));
    FUZZ_CHECK(!s->khh || finite_real(s->khh, s->nmode * s->nmode));
    for (size_t q = 0; q < s->nmass; q++)
        FUZZ_CHECK(s->mrow[q] < 6 * s->ngrid && s->mcol[q] < 6 * s->ngrid && isfinite(s->mval[q]));
    interp_struct_free(s);
}

static void run_loads(const fixed *fx, const fl_matfile *f, const char *path, const fl_matfile *eomf,
                      const char *eom_path)
{
    fl_ctx ctx;
    fuzz_ctx(&ctx, "loads");
    loads_model m = {0};
    int r = loads_check_modal_kind(&ctx, f, path);
    if (!r)
        r = loads_model_build(&ctx, f, path, fx->model, fx->boxes, &m);
    if (!r) {
        size_t n = m.n;
        FUZZ_CHECK(m.coord && m.phig && finite_real(m.phig, 6 * m.ngrid * n));
        for (size_t c = 0; c < n; c++)
            FUZZ_CHECK(m.coord[c] != NULL);
        FUZZ_CHECK(finite_real(m.grid_x, 3 * m.ngrid));
        if (m.phikd) {
            FUZZ_CHECK(m.nbox == fx->boxes->nbox && m.phikc && m.phiks);
            FUZZ_CHECK(finite_real(m.phikd, m.nbox * n) && finite_real(m.phikc, m.nbox * n) &&
                       finite_real(m.phiks, m.nbox * n));
        }
        if (eomf) {
            loads_flight fc = {0};
            r = loads_read_eom(&ctx, eomf, eom_path, f, path, &m, &fc);
            if (!r) {
                FUZZ_CHECK(fc.vel > 0 && fc.refc > 0 && isfinite(fc.mach) && isfinite(fc.qbar));
                for (size_t c = 0; c < n; c++) {
                    FUZZ_CHECK(m.coord[c] && m.coord[c][0]);
                    for (size_t d = 0; d < c; d++)
                        FUZZ_CHECK(strcmp(m.coord[c], m.coord[d]) != 0);
                }
            }
        }
    }
    if (r)
        fuzz_check_failure(&ctx, r);
    loads_model_free(&m);
    fl_ctx_done(&ctx);
}

/* eom's reading of the aerodynamic file: the reduced frequencies of QHH (option 1) and AJJ (2, 3) at the flight
 * Mach number, and at each the coordinates (QHH, QHJ, QHG) and boxes (AJJ, QHJ) checked as option1/option2 do. */
static int run_eom_aero(fl_ctx *ctx, const fixed *fx, const fl_matfile *aero, const char *aero_path,
                        const char *modal_path, const eom_coords *co)
{
    static const char *const names[2] = {"QHH", "AJJ"};
    for (int t = 0; t < 2; t++) {
        if (!fl_matfile_find(aero, names[t], NULL))
            continue;
        double *kf = NULL;
        size_t nk = 0;
        int r = eom_aero_klist(ctx, aero, aero_path, names[t], &fx->cond, &kf, &nk);
        if (!r) {
            FUZZ_CHECK(nk > 0);
            for (size_t i = 0; i < nk; i++)
                FUZZ_CHECK(isfinite(kf[i]) && (i == 0 || kf[i] > kf[i - 1]));
        }
        for (size_t i = 0; !r && i < nk; i++) {
            char sel[96];
            snprintf(sel, sizeof sel, "MACH=%.17g,KFREQ=%.17g", fx->cond.mach, kf[i]);
            const fl_matrix *m = fl_matfile_find(aero, names[t], sel);
            FUZZ_CHECK(m != NULL);   /* the k list came from these matrices */
            if (t == 0) {
                const fl_matrix *qhj = fl_matfile_find(aero, "QHJ", sel), *qhg = fl_matfile_find(aero, "QHG", sel);
                r = eom_check_coord_labels(ctx, aero_path, modal_path, co, m, true);
                if (!r && qhj && !(r = eom_check_coord_labels(ctx, aero_path, modal_path, co, qhj, false)))
                    r = fl_aerobox_check_labels(ctx, aero_path, FUZZ_DECK, fx->boxes, qhj, false);
                if (!r && qhg)
                    r = eom_check_coord_labels(ctx, aero_path, modal_path, co, qhg, false);
            } else if (!(r = fl_aerobox_check_labels(ctx, aero_path, FUZZ_DECK, fx->boxes, m, true))) {
                r = fl_aerobox_check_labels(ctx, aero_path, FUZZ_DECK, fx->boxes, m, false);
            }
        }
        free(kf);
        if (r)
            return r;
    }
    return FL_EXIT_OK;
}

static void run_eom(const fixed *fx, const fl_matfile *f, const char *path, const fl_matfile *aero,
                    const char *aero_path)
{
    fl_ctx ctx;
    fuzz_ctx(&ctx, "eom");
    eom_coords co = {0};
    eom_boxmodes bm = {0};
    int r = eom_check_modal_kind(&ctx, f, path);
    if (!r)
        r = eom_coords_read(&ctx, f, path, fx->deck, &fx->setup, &co);
    if (!r) {
        size_t n = co.n;
        FUZZ_CHECK(n > 0 && co.label && co.up_label && co.type && co.freq);
        for (size_t c = 0; c < n; c++) {
            FUZZ_CHECK(co.label[c] && co.up_label[c]);
            for (size_t d = 0; d < c; d++)
                FUZZ_CHECK(strcmp(co.label[c], co.label[d]) != 0);
        }
        FUZZ_CHECK(finite_real(co.mhh, n * n) && finite_real(co.khh, n * n) && finite_real(co.bhh, n * n));
        FUZZ_CHECK(finite_real(co.freq, n));
        if (fl_matfile_find(f, "PHIKD", NULL) || fl_matfile_find(f, "PHIJ", NULL)) {
            r = eom_boxmodes_read(&ctx, f, path, fx->boxes, &co, &bm);
            if (!r) {
                FUZZ_CHECK(bm.nbox == fx->boxes->nbox && bm.n == n);
                FUZZ_CHECK(finite_real(bm.zd, bm.nbox * n) && finite_real(bm.zc, bm.nbox * n) &&
                           finite_real(bm.sc, bm.nbox * n));
                if (aero) {
                    size_t nmoved = 0;
                    r = eom_check_aero_kind(&ctx, aero, aero_path, fx->setup.option);
                    if (!r)
                        r = run_eom_aero(&ctx, fx, aero, aero_path, path, &co);
                    if (!r)
                        r = eom_force_points(&ctx, aero, aero_path, fx->cond.mach, fx->boxes, &bm, &nmoved);
                    if (!r)
                        FUZZ_CHECK(nmoved <= bm.nbox && finite_real(bm.zd, bm.nbox * n) &&
                                   finite_real(bm.zc, bm.nbox * n));
                }
            }
        }
    }
    if (r)
        fuzz_check_failure(&ctx, r);
    eom_boxmodes_free(&bm);
    eom_coords_free(&co);
    fl_ctx_done(&ctx);
}

static void run_dublat_flexstab(const fixed *fx, const fl_matfile *f, const char *path)
{
    const fl_matrix *kd = fl_matfile_find(f, "PHIKD", NULL), *kc = fl_matfile_find(f, "PHIKC", NULL),
                    *ks = fl_matfile_find(f, "PHIKS", NULL), *phij = fl_matfile_find(f, "PHIJ", NULL),
                    *kh = fl_matfile_find(f, "KHH", NULL);
    size_t nb = fx->boxes->nbox;
    fl_ctx ctx;
    if ((kd && kc && ks) || phij) {
        fuzz_ctx(&ctx, "dublat");
        dublat_modes m = {0};
        int r = kd && kc && ks ? dublat_modes_from_interp(&ctx, kd, kc, ks, path, fx->boxes, &m)
                               : dublat_modes_from_matrix(&ctx, phij, path, fx->boxes, &m);
        if (r) {
            fuzz_check_failure(&ctx, r);
        } else {
            FUZZ_CHECK(m.n == nb && m.h > 0 && m.labels);
            FUZZ_CHECK(finite_complex(m.zd, nb * m.h) && finite_complex(m.zc, nb * m.h) &&
                       finite_complex(m.sc, nb * m.h));
        }
        dublat_modes_free(&m);
        fl_ctx_done(&ctx);
    }
    if (kd && kc && ks && kh) {
        fuzz_ctx(&ctx, "flexstab");
        fs_modes m = {0};
        int r = fs_modes_from_interp(&ctx, kd, kc, ks, kh, fl_matfile_find(f, "MHH", NULL), path, fx->boxes, &m);
        if (r) {
            fuzz_check_failure(&ctx, r);
        } else {
            FUZZ_CHECK(m.n == nb && m.h > 0);
            FUZZ_CHECK(finite_real(m.wd, nb * m.h) && finite_real(m.wc, nb * m.h) && finite_real(m.s, nb * m.h));
            FUZZ_CHECK(finite_real(m.khh, m.h * m.h) && (!m.mhh || finite_real(m.mhh, m.h * m.h)));
        }
        fs_modes_free(&m);
        fl_ctx_done(&ctx);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const fixed *fx = fixed_deck();
    const char *path[2];
    bool second;
    if (fuzz_upstream_files(data, size, path, &second) < 0)
        return 0;
    run_interp(fx, path[0]);

    /* the others read the file once through the upstream check, as their main.c does */
    fl_ctx ctx;
    fuzz_ctx(&ctx, "fuzz_upstream_modal");
    fl_matfile *f = NULL, *g = NULL;
    int r = fl_matfile_read_upstream(&ctx, path[0], NULL, fx->deck->hash, NULL, &f);
    if (r) {
        check_refusal(&ctx, r);
        return 0;
    }
    if (second && (r = fl_matfile_read_upstream(&ctx, path[1], NULL, fx->deck->hash, NULL, &g)))
        fuzz_check_failure(&ctx, r);
    fl_ctx_done(&ctx);
    run_loads(fx, f, path[0], g, path[1]);
    run_eom(fx, f, path[0], g, path[1]);
    run_dublat_flexstab(fx, f, path[0]);
    fl_matfile_free(f);
    fl_matfile_free(g);
    return 0;
}
