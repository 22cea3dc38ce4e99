/*
 * fl_aerobox.h - the geometry of the doublet-lattice boxes of CAERO1 lifting surfaces: the ONE routine
 * that interp and dublat both use, so that they agree on every box's id, corners, doublet line,
 * collocation point, normal, chord, span and area.
 *
 * Cards (Nastran meaning, docs/cards.md):
 *   CAERO1 EID PID CP NSPAN NCHORD LSPAN LCHORD IGID / X1 Y1 Z1 X12 X4 Y4 Z4 X43
 *   PAERO1 PID B1 ... B6   (must exist for every CAERO1 PID; the body ids are not used here)
 *   AEFACT SID D1 D2 ...   (division points as fractions 0..1 when NSPAN or NCHORD is 0/blank)
 *   AERO   ACSID ...       (the aerodynamic coordinate system; must be rectangular)
 *
 * Geometry (every coordinate in the AERODYNAMIC system ACSID, x downstream; ACSID = 0 is basic):
 *   Points 1 (inboard leading edge) and 4 (outboard leading edge) are given in system CP and converted
 *   to ACSID; the side edges 1-2 and 4-3 are parallel to the aerodynamic x axis, with chords X12 and X43.
 *   A point of the panel with span fraction s (0 at edge 1-2, 1 at edge 4-3) and chord fraction c (0 at the
 *   leading edge, 1 at the trailing edge) is
 *        P(s, c) = P1 + s (P4 - P1) + c [X12 + s (X43 - X12)] ex.
 *   Span fractions s_0 = 0 < s_1 < ... < s_NSPAN = 1 (equal, or AEFACT LSPAN), chord fractions
 *   c_0 = 0 < ... < c_NCHORD = 1 (equal, or AEFACT LCHORD).
 *   Box (strip i, row j), 0-based, has id EID + j + NCHORD*i: ids run chordwise first, from the leading edge
 *   of the inboard strip, then strip by strip outboard, as Nastran numbers them.
 *   corner[0] = P(s_i, c_j)       inboard leading edge       corner[1] = P(s_i, c_j+1)   inboard trailing
 *   corner[2] = P(s_i+1, c_j+1)   outboard trailing edge     corner[3] = P(s_i+1, c_j)   outboard leading
 *   With sm = (s_i + s_i+1)/2 and dc = c_j+1 - c_j:
 *   doublet line (the 1/4-chord line): from P(s_i, c_j + dc/4) to P(s_i+1, c_j + dc/4); its midpoint
 *     dmid = P(sm, c_j + dc/4);
 *   collocation point coll = P(sm, c_j + 3 dc/4) (3/4 chord at mid-span);
 *   reference point ref = P(sm, c_j + dc/2) (mid-chord at mid-span = mean of the four corners): the point
 *     of the box's two motion degrees of freedom in dublat's D1JK/D2JK/SKJ;
 *   span direction espan = unit vector of (P4 - P1) with its x component removed (it lies in the y-z
 *     plane); normal n = ex x espan (so a wing with P4 to starboard has n = +z, a fin with P4 above P1
 *     has n = -y); dihedral gamma = atan2(espan.z, espan.y): n = (0, -sin gamma, cos gamma);
 *   span = the box's extent along espan (length of the doublet line projected on the y-z plane; the
 *     semi-span of the doublet line is e = span/2);
 *   chord = dc [X12 + sm (X43 - X12)] (the x-length of the box at mid-span);
 *   area = chord * span (exact for the trapezoid: its parallel sides are streamwise);
 *   tan_sweep = dx/d(span) of the doublet line.
 * Positions and vectors in basic are obtained with fl_aerobox_point_to_basic / fl_aerobox_vector_to_basic.
 */
#ifndef FL_AEROBOX_H
#define FL_AEROBOX_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>
#include "fl_msg.h"
#include "fl_deck.h"
#include "fl_cards.h"
#include "fl_matrix.h"

/* What a j-set element is (docs/dublat.md "Bodies"): a CAERO1 lifting box, a slender-body element of a
 * CAERO2 body moving along z or y, or an interference panel on a CAERO2 body's interference tube. */
typedef enum fl_boxkind { FL_BOX_LIFT = 0, FL_BOX_BODY_Z = 1, FL_BOX_BODY_Y = 2, FL_BOX_INTERF = 3 } fl_boxkind;

typedef struct fl_aerobox {
    int64_t id;             /* box id (EID + j + NCHORD*i)                                           */
    int64_t caero;          /* EID of the CAERO1 the box belongs to                                   */
    int64_t igid;           /* interference group of its panel                                        */
    size_t panel;           /* index of the panel in fl_aerobox_set.panel                             */
    int strip, row;         /* i (spanwise, 0 inboard) and j (chordwise, 0 at the leading edge)       */
    double corner[4][3];    /* corners in the aero system (order above), length units of the deck    */
    double dl[2][3];        /* doublet-line (1/4-chord) ends: [0] inboard side, [1] outboard side     */
    double dmid[3];         /* doublet-line midpoint                                                  */
    double coll[3];         /* collocation point (3/4 chord, mid-span)                                */
    double ref[3];          /* reference point (mid-chord, mid-span)                                  */
    double normal[3];       /* unit normal                                                            */
    double espan[3];        /* unit span direction (y-z plane)                                        */
    double gamma;           /* dihedral angle, rad                                                    */
    double chord;           /* mid-span chord                                                         */
    double span;            /* y-z extent of the box                                                  */
    double area;            /* chord * span                                                           */
    double tan_sweep;       /* tangent of the doublet line's sweep angle                              */
    /* CAERO2 elements only (kind != FL_BOX_LIFT; zero for lifting boxes):                                */
    fl_boxkind kind;
    size_t body;            /* index of the body in fl_aerobox_set.body                               */
    double x0, x1;          /* slender element: its stations along the body axis (aero x)             */
    double sapp;            /* slender element: apparent-mass area of the cross-section for its motion
                               (pi b^2, b the half-extent across the motion) at its downstream station */
    double halfext;         /* slender element: half-extent across the motion (half-width for z, half-
                               height for y); interference panel: tube half-width at the element      */
    /* A slender element's span is 2 halfext, its chord the element length, its area span * chord, or
     * half of it for a body on the x-z plane of a half model (SYMXZ != 0): that model carries half the
     * body. Its points (dmid, coll, ref) are the axis point at the element centre.                     */
} fl_aerobox;

/* A CAERO2 body (bodies lie along the aerodynamic x axis). Its j-set elements follow the CAERO1 boxes
 * in fl_aerobox_set.box: nsb slender z elements (ORIENT Z or ZY), then nsb slender y elements (ORIENT Y
 * or ZY), then the interference panels: sector by sector (theta increasing), each along x from the nose,
 * when all interference elements use one theta array; element by element otherwise. */
typedef struct fl_aerobody {
    int64_t eid, pid, igid;
    bool zmotion, ymotion;  /* ORIENT Z, Y or ZY                                                      */
    double p1[3];           /* nose point (aero system)                                               */
    double length;          /* X12                                                                    */
    double width, ar;       /* PAERO2 WIDTH (reference half-width) and AR (height / width)            */
    int nsb, nint;          /* slender elements, interference elements (axial)                        */
    size_t first;           /* index of its first element in fl_aerobox_set.box                       */
    size_t nslender;        /* slender elements in box[] (nsb or 2 nsb)                               */
    size_t ninterf;         /* interference panels in box[]                                           */
    const fl_card *card, *pcard;   /* the CAERO2 and PAERO2 cards (owned by the deck)                 */
} fl_aerobody;

typedef struct fl_aeropanel {
    int64_t eid, pid, igid;
    int nspan, nchord;
    size_t first;           /* index of its first box in fl_aerobox_set.box                           */
    const fl_card *card;    /* the CAERO1 card (owned by the deck)                                    */
    int64_t bodies[6];      /* PAERO1 B1..B6: the CAERO2 bodies this panel interferes with            */
    int nbodies;
} fl_aeropanel;

typedef struct fl_aerobox_set {
    fl_aerobox *box;        /* nbox boxes, panel by panel in card order, each panel in id order        */
    size_t nbox;
    fl_aeropanel *panel;    /* npanel CAERO1 panels in card order                                     */
    size_t npanel;
    size_t *by_id;          /* nbox indices into box, sorted by box id (for fl_aerobox_find)           */
    size_t nlift;           /* boxes [0, nlift) are CAERO1 boxes; CAERO2 elements follow              */
    fl_aerobody *body;      /* nbody CAERO2 bodies in card order (NULL, 0 without CAERO2)             */
    size_t nbody;
    int64_t acsid;          /* aerodynamic coordinate system (AERO ACSID, 0 when AERO is absent)       */
    double origin[3];       /* its origin in basic                                                    */
    double t[3][3];         /* t[k]: its axis k (x, y, z) as a unit vector in basic                    */
} fl_aerobox_set;

/*
 * Build every CAERO1 panel's boxes. Checked (FL_EXIT_INPUT, message naming the card, field and line):
 * missing PAERO1, missing CP or non-rectangular ACSID, missing points (X1..Z1 and X4..Z4 must be given),
 * NSPAN/NCHORD < 0 or both NSPAN and LSPAN absent, AEFACT missing, of the wrong length or not increasing
 * strictly from 0 to 1 (tolerance 1e-9), X12 <= 0, X43 < 0, zero span (P4 - P1 along x), boxes with a
 * non-positive area, box ids that overlap another panel's, and collocation points of different panels
 * that coincide (closer than 1e-9 times the largest box span: overlapping surfaces).
 */
int fl_aerobox_build(fl_ctx *ctx, const fl_deck *deck, const fl_model *model, fl_aerobox_set **out);

/* CAERO2/PAERO2 bodies (fl_aerobody.c, called by fl_aerobox_build after the CAERO1 boxes): slender
 * elements and interference panels appended to s->box, PAERO1 body lists checked. Definitions and
 * checks in docs/cards.md (CAERO2, PAERO2) and docs/dublat.md ("Bodies"). */
int fl_aerobody_build(fl_ctx *ctx, const fl_deck *deck, const fl_model *model, fl_aerobox_set *s, size_t *cap);
/* After the ids are indexed: lifting boxes inside a body's cross-section (error when the panel does not
 * list the body on its PAERO1, warning when it does). */
int fl_aerobody_check_piercing(fl_ctx *ctx, const fl_aerobox_set *s);

/* True when elements i and j (indices in s->box) interact aerodynamically: the same IGID and, between a
 * lifting box and a body element, the body listed on the panel's PAERO1. */
bool fl_aerobox_interact(const fl_aerobox_set *s, size_t i, size_t j);
/* True for slender-body elements (FL_BOX_BODY_Z, FL_BOX_BODY_Y). */
static inline bool fl_aerobox_slender(const fl_aerobox *b)
{
    return b->kind == FL_BOX_BODY_Z || b->kind == FL_BOX_BODY_Y;
}
void fl_aerobox_free(fl_aerobox_set *s);

/* Index of the box with this id, or -1 (binary search over the ids). */
long fl_aerobox_find(const fl_aerobox_set *s, int64_t id);

/* Basic position -> aero system. */
void fl_aerobox_basic_to_aero(const fl_aerobox_set *s, const double xb[3], double xa[3]);
/* Division points of one direction of card c: field fn (count, name nname) > 0 gives equal parts, else
 * the AEFACT of field fl (name lname) with fractions strictly increasing from 0 to 1 (whole) or within
 * [0, 1] (!whole: a part of the length); *fr_out (n+1 values, allocated) and *n_out. */
int fl_aerobox_divisions(fl_ctx *ctx, const fl_card *c, const fl_model *m, size_t fn, const char *nname,
                         size_t fl, const char *lname, bool whole, int *n_out, double **fr_out);
/* Aero-system position / vector -> basic. */
void fl_aerobox_point_to_basic(const fl_aerobox_set *s, const double xa[3], double xb[3]);
void fl_aerobox_vector_to_basic(const fl_aerobox_set *s, const double va[3], double vb[3]);

/* The rows (rows true) or columns of m, a matrix of an aerodynamic file (AJJ, SKJ, QHJ, ...) labelled "box ID",
 * are the deck's boxes in order: the count and, when m has labels, every label. Fails (FL_EXIT_INPUT) naming the
 * file, the deck and the first box that differs: the aerodynamic file was made from other boxes. */
int fl_aerobox_check_labels(fl_ctx *ctx, const char *aero_path, const char *deck_path, const fl_aerobox_set *boxes,
                            const fl_matrix *m, bool rows);

#endif
