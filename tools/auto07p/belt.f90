!---------------------------------------------------------------------------------------------
! AUTO-07p model of the belt oscillator with LuGre friction (docs/periodic.md, docs/model.md), used
! to cross-check stickslip's cycle branch. Scaled state (as stickslip scales its unknowns):
!   x = 1e-2 U(1) [m], y = 1e-1 U(2) [m/s], z = 1e-5 U(3) [m].
! PAR(1) = sigma2, PAR(2) = v_b; the other parameters are the paper's Table 1, delta = 1.
!---------------------------------------------------------------------------------------------
SUBROUTINE FUNC(NDIM,U,ICP,PAR,IJAC,F,DFDU,DFDP)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM,NDIM), DFDP(NDIM,*)
  DOUBLE PRECISION, PARAMETER :: m=1d0, k=1d2, s0=1d5, fc=1d0, fs=1.5d0, vs=1d-3
  DOUBLE PRECISION, PARAMETER :: sx=1d-2, sy=1d-1, sz=1d-5
  DOUBLE PRECISION s1, s2, vb, x, y, z, vr, g, zdot, frc
  s1 = SQRT(1d5)
  s2 = PAR(1)
  vb = PAR(2)
  x = sx*U(1)
  y = sy*U(2)
  z = sz*U(3)
  vr = vb - y
  g = fc + (fs - fc)*EXP(-ABS(vr)/vs)
  zdot = vr - s0*ABS(vr)*z/g
  frc = s0*z + s1*zdot + s2*vr
  F(1) = y/sx
  F(2) = (frc - k*x)/m/sy
  F(3) = zdot/sz
END SUBROUTINE FUNC

SUBROUTINE STPNT(NDIM,U,PAR,T)
  ! The sliding equilibrium at sigma2 = 100 (paper Eqs. 4, 5).
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(IN) :: T
  DOUBLE PRECISION g
  PAR(1) = 100d0
  PAR(2) = 1.75d-3
  g = 1d0 + 0.5d0*EXP(-PAR(2)/1d-3)
  U(1) = (g + PAR(1)*PAR(2))/1d2/1d-2
  U(2) = 0d0
  U(3) = g/1d5/1d-5
END SUBROUTINE STPNT

SUBROUTINE BCND
END SUBROUTINE BCND
SUBROUTINE ICND
END SUBROUTINE ICND
SUBROUTINE FOPT
END SUBROUTINE FOPT
SUBROUTINE PVLS
END SUBROUTINE PVLS
