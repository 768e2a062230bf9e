/* The equations of motion of the large-angle model in w, written once
 * for every kind of number they are evaluated in (included by
 * model_large.c, which defines before each inclusion):
 *   T          the number type (jet: value, one directional derivative,
 *              gradient and the gradient of that derivative; dual: value
 *              and one directional derivative)
 *   T_OUT      the struct of outputs, core_out_jet or core_out_dual
 *   CORE_NAME  the function's name
 *   OP(name)   the arithmetic on T: add, sub, scale, mul, chain, sqrt,
 *              div, one (the constant 1)
 * C has no templates; an include with macros keeps one text of the
 * equations for both kinds of number, so that the cheap right-hand side
 * and the exact Jacobian cannot drift apart.
 *
 * docs/large-angle-model.md, section 6. The comment above each block
 * gives the formula it evaluates. Every output is affine in psi' = w[5]
 * (evaluate() relies on it: a change that makes psi' enter non-linearly
 * must replace its one-step solve by an iteration). pc: core_prepare at
 * the values of w. */
static CORE_INLINE void CORE_NAME(const cylstab_model *restrict m, double nu,
                      const T *restrict w,
                      const core_pre *restrict pc, T_OUT *restrict o) {
  const cylstab_model *b = m;
  const T *th = &w[W_TH], *dth = &w[W_DTH], *ga = &w[W_GA];
  const T *dga = &w[W_DGA], *be = &w[W_BE], *dps = &w[W_DPS];
  const double(*d)[CYLSTAB_AERO_MAX_ORDER + 1] = pc->d;
  T cxa, cza, my, sth, cth, sga, cga, cbe, x, y;
  OP(chain)(&cxa, be, d[CYLSTAB_AERO_CXA][0], d[CYLSTAB_AERO_CXA][1],
         d[CYLSTAB_AERO_CXA][2]);
  OP(chain)(&cza, be, d[CYLSTAB_AERO_CZA][0], d[CYLSTAB_AERO_CZA][1],
         d[CYLSTAB_AERO_CZA][2]);
  OP(chain)(&my, be, d[CYLSTAB_AERO_MY][0], d[CYLSTAB_AERO_MY][1],
         d[CYLSTAB_AERO_MY][2]);
  /* sin and cos with their derivatives */
  OP(chain)(&sth, th, pc->sth, pc->cth, -pc->sth);
  OP(chain)(&cth, th, pc->cth, -pc->sth, -pc->cth);
  OP(chain)(&sga, ga, pc->sga, pc->cga, -pc->sga);
  OP(chain)(&cga, ga, pc->cga, -pc->sga, -pc->cga);
  OP(chain)(&cbe, be, pc->cbe, -pc->sbe, -pc->cbe);

  /* relative velocity of the centre in the axes after the first two
   * rotations: (D, -nu sin theta, -N); rho = its part normal to y:
   * N = gamma' cos theta, D = nu cos theta + theta', rho^2 = N^2 + D^2,
   * u^2 = rho^2 + nu^2 sin^2 theta */
  T *N = &o->N, *D = &o->D, *u = &o->u, rho2, rho, u2;
  OP(mul)(N, dga, &cth);
  OP(scale)(D, &cth, nu);
  OP(add)(D, D, dth);
  OP(mul)(&rho2, N, N);
  OP(mul)(&x, D, D);
  OP(add)(&rho2, &rho2, &x);
  OP(sqrt)(&rho, &rho2);
  if (b->rel_speed == CYLSTAB_REL_SPEED_PRINTED) {
    /* (7): u^2 = nu^2 (1 + 2 cos theta theta' / nu), the last two terms of
     * the exact u^2 dropped (rel_speed = printed) */
    OP(mul)(&x, &cth, dth);
    OP(scale)(&x, &x, 2.0 * nu);
    OP(one)(&y);
    OP(scale)(&y, &y, nu * nu);
    OP(add)(&u2, &y, &x);
  } else {
    OP(mul)(&x, &sth, &sth);
    OP(scale)(&x, &x, nu * nu);
    OP(add)(&u2, &rho2, &x);
  }
  OP(sqrt)(u, &u2);

  /* body yaw rate wy = psi' - gamma' sin theta; the stabilizer's extra
   * sideslip dpsi_s = k wy cos(beta) / rho (k = L/(2l), rho = u cos alpha);
   * its crosswind force adds to the body's: cz = cza - czs dpsi_s */
  T *wy = &o->wy, dpsi_s, cz;
  OP(mul)(&x, dga, &sth);
  OP(sub)(wy, dps, &x);
  /* stab_rate = psi_dot: the paper's literal psi' of (9) in place of wy */
  OP(mul)(&x, b->stab_rate == CYLSTAB_STAB_RATE_PSI_DOT ? dps : wy, &cbe);
  OP(div)(&dpsi_s, &x, &rho);
  OP(scale)(&dpsi_s, &dpsi_s, b->k);
  OP(scale)(&x, &dpsi_s, b->czs);
  OP(sub)(&cz, &cza, &x);

  /* aerodynamic moments about the suspension point / (m g l) in the axes
   * x1, z1: roll -R (cxa u N + cz u^2 D / rho),
   * pitch R (cz u^2 N / rho - cxa u D) */
  T czr, cxu, aero_x, aero_z;
  OP(mul)(&x, &cz, &u2);
  OP(div)(&czr, &x, &rho);
  OP(mul)(&cxu, &cxa, u);
  OP(mul)(&x, &cxu, N);
  OP(mul)(&y, &czr, D);
  OP(add)(&aero_x, &x, &y);
  OP(scale)(&aero_x, &aero_x, -b->R);
  OP(mul)(&x, &czr, N);
  OP(mul)(&y, &cxu, D);
  OP(sub)(&aero_z, &x, &y);
  OP(scale)(&aero_z, &aero_z, b->R);

  /* Euler's equations (1) with Jx = Jz = m l^2, in the axes x1, y, z1
   * (j = Jy/(m l^2)):
   * gamma'' cos theta = 2 gamma' theta' sin theta + j wy theta' - sin gamma
   *                     + aero_x
   * theta'' = -gamma'^2 sin theta cos theta - j wy gamma' cos theta
   *           - sin theta cos gamma + aero_z */
  T jwy, gdt, acc;
  OP(scale)(&jwy, wy, m->Jy_ml2);
  OP(mul)(&gdt, dga, dth);
  OP(mul)(&acc, &gdt, &sth);
  OP(scale)(&acc, &acc, 2.0);
  OP(mul)(&x, &jwy, dth);
  OP(add)(&acc, &acc, &x);
  OP(sub)(&acc, &acc, &sga);
  OP(add)(&acc, &acc, &aero_x);
  OP(div)(&o->gdd, &acc, &cth);
  OP(mul)(&x, dga, dga);
  OP(mul)(&y, &sth, &cth);
  OP(mul)(&acc, &x, &y);
  OP(mul)(&x, &jwy, dga);
  OP(mul)(&x, &x, &cth);
  OP(add)(&acc, &acc, &x);
  OP(sub)(&acc, &aero_z, &acc);
  OP(mul)(&x, &sth, &cga);
  OP(sub)(&o->tdd, &acc, &x);

  /* eps' from tan eps = N / D: eps' = (D N' - N D') / rho^2 with
   * N' = gamma'' cos theta - gamma' theta' sin theta,
   * D' = theta'' - nu theta' sin theta; beta' = psi' - eps' */
  T dN, dD;
  OP(mul)(&dN, &o->gdd, &cth);
  OP(mul)(&x, &gdt, &sth);
  OP(sub)(&dN, &dN, &x);
  OP(mul)(&x, dth, &sth);
  OP(scale)(&x, &x, nu);
  OP(sub)(&dD, &o->tdd, &x);
  OP(mul)(&x, D, &dN);
  OP(mul)(&y, N, &dD);
  OP(sub)(&x, &x, &y);
  OP(div)(&o->deps, &x, &rho2);
  OP(sub)(&o->dbe, dps, &o->deps);

  /* yaw, Jy wy' = L'_y:
   * psi'' = gamma'' sin theta + gamma' theta' cos theta + R1 u^2 mom,
   * mom = my - mys dpsi_s + mu (L/l) (1 - delta beta^2) beta' / u
   * (the rotational derivative (5) at the reduced rate (L/l) beta' / u) */
  T mom;
  OP(mul)(&x, be, be);
  OP(scale)(&x, &x, -b->delta);
  OP(one)(&y);
  OP(add)(&x, &x, &y);
  OP(mul)(&x, &x, &o->dbe);
  OP(div)(&mom, &x, u);
  OP(scale)(&mom, &mom, b->mu * b->L_over_l);
  OP(add)(&mom, &mom, &my);
  OP(scale)(&x, &dpsi_s, b->mys);
  OP(sub)(&mom, &mom, &x);
  OP(mul)(&mom, &mom, &u2);
  OP(scale)(&mom, &mom, b->R1);
  OP(mul)(&x, &o->gdd, &sth);
  OP(mul)(&y, &gdt, &cth);
  OP(add)(&x, &x, &y);
  OP(add)(&o->pdd, &x, &mom);
}

