"""Variational equations of a run as numpy code. GENERATED FILE: do not edit.

Written by ``python -m rollerracer.symbolic.variational`` from the derived v1' of (2.6) (the
structure of ``_generated.py``) and the kinematics of the constraints.  ``rhs_jacobian``
returns the right-hand side F of the state (v1, psi, x, y) and, row by row (F_v1, F_psi, F_x,
F_y), its partial derivatives with respect to the columns ``JACOBIAN_COLUMNS``: the state,
the reduced parameters, then (phi, dphi, ddphi).  ``reduced_jacobian`` returns, row by row
for ``REDUCED_NAMES``, the derivatives of the reduced parameters with respect to
``PHYSICAL_NAMES``.  Both take scalars.
"""

# ruff: noqa: E501

import numpy

STATE_NAMES = ('v1', 'psi', 'x', 'y')
JACOBIAN_COLUMNS = ('v1', 'psi', 'x', 'y', 'J1', 'J2', 'M', 'c1', 'c2', 'delta', 'eps', 'k1', 'k2', 'b1', 'b2', 'phi', 'dphi', 'ddphi')
REDUCED_NAMES = ('J1', 'J2', 'M', 'c1', 'c2', 'delta', 'eps', 'k1', 'k2', 'b1', 'b2')
PHYSICAL_NAMES = ('m1', 'm2', 'a1', 'a2', 'c1', 'c2', 'I1', 'I2', 'b1', 'b2', 'h1', 'h2', 'kappa1', 'kappa2')


def rhs_jacobian(v1, psi, x, y, phi, dphi, ddphi, J1, J2, M, c1, c2, delta, eps, k1, k2, b1, b2):
    """(F_v1, F_psi, F_x, F_y, then dF/dJACOBIAN_COLUMNS row by row) at one instant."""
    x0 = J1*c2
    x1 = -x0
    x2 = numpy.cos(phi)
    x3 = c1*x2
    x4 = J2*c2 + J2*x3 + x1
    x5 = numpy.sin(phi)
    x6 = c2**2
    x7 = x2**2
    x8 = J1*x7
    x9 = 2*c2
    x10 = M*x9
    x11 = c1**2
    x12 = x11*x7
    x13 = J1 + M*x12 + M*x6 + x10*x3 - x8
    x14 = x13**(-1.0)
    x15 = x14*x5
    x16 = x15*x4
    x17 = J1*c1
    x18 = c2*delta
    x19 = delta*x3
    x20 = x0*x2 + x17 + x18 + x19
    x21 = v1*x5
    x22 = x20*x21
    x23 = c2 + x3
    x24 = x23**(-1.0)
    x25 = dphi*x24
    x26 = x14*x25
    x27 = b1**2
    x28 = k1*x27
    x29 = k2*x11
    x30 = k2*x6
    x31 = b2**2
    x32 = k2*x31
    x33 = c2*x28 + c2*x29 + x3*x30 - x3*x32
    x34 = 2*x14
    x35 = x34*x5
    x36 = x33*x35
    x37 = x14*x24
    x38 = dphi**2
    x39 = c2**3
    x40 = c1*c2
    x41 = eps*x6
    x42 = 2*x41
    x43 = eps*x12
    x44 = -c1*x0 + c2*x43 + delta*x12 + eps*x39 + x18*x3 + x3*x42 + x40*x8
    x45 = x38*x44
    x46 = x6*x7
    x47 = k1*x9
    x48 = 2*k2
    x49 = c2*x3
    x50 = x28 + x29 + x48*x49
    x51 = -k1*x12 + k1*x27*x7 - k1*x6 + k2*x31*x7 - k2*x46 - x3*x47 - x32 - x50
    x52 = c2*dphi
    x53 = -x21 - x52
    x54 = x24*x53
    x55 = numpy.cos(psi)
    x56 = numpy.sin(psi)
    x57 = c1*x54*x56 + v1*x55
    x58 = x54*x55
    x59 = c1*x58 - v1*x56
    x60 = x24*x5
    x61 = dphi*x14
    x62 = ddphi*x15
    x63 = c2*x2
    x64 = x21*x26
    x65 = x7 - 1
    x66 = x13**(-2.0)
    x67 = x40*x7
    x68 = x65*x66
    x69 = x22*x25
    x70 = 2*x5
    x71 = dphi*x33
    x72 = x70*x71
    x73 = ddphi*x4*x5
    x74 = x3*x9
    x75 = x12 + x6 + x74
    x76 = -x66*x75
    x77 = x24*x45
    x78 = 2*v1*x51
    x79 = delta*x2
    x80 = x40*x48
    x81 = x2*x32
    x82 = dphi*x35
    x83 = 2*k1
    x84 = c1*x7
    x85 = v1*x34
    x86 = 2*M
    x87 = x66*(-x63*x86 - x84*x86)
    x88 = x23**(-2.0)
    x89 = x14*x88
    x90 = dphi*x89
    x91 = x22*x90
    x92 = c1*delta
    x93 = x37*x38
    x94 = x45*x89
    x95 = J1*x2
    x96 = x66*(-x10 - x3*x86)
    x97 = x3*x6
    x98 = 4*x15
    x99 = b1*x83
    x100 = b2*x48
    x101 = c1*x5**2
    x102 = c1*x5
    x103 = x0*x5
    x104 = v1*x2
    x105 = x5*x86
    x106 = x11*x2
    x107 = x105*x106 + x105*x40 - x70*x95
    x108 = x107*x66
    x109 = x5*x83
    x110 = x11*x70
    x111 = x53*x88
    x112 = c1*x56
    x113 = x111*x56
    x114 = x11*x5
    x115 = x24*x40
    x116 = c1*x55
    x117 = x111*x55
    return (
        ddphi*x16 - dphi*x36 + v1*x34*x51 - x22*x26 + x37*x45,
        x54,
        x57,
        -x59,
        2*x14*x51 - x20*x60*x61,
        0.0,
        0.0,
        0.0,
        -c2*x62 + ddphi*x4*x5*x65*x66 + 2*v1*x51*x65*x66 + x14*x24*x38*(-x40 + x67) + x24*x38*x44*x65*x66 - x64*(c1 + x63) - x68*x69 - x68*x72,
        x23*x62,
        -x69*x76 - x72*x76 + x73*x76 + x76*x77 + x76*x78,
        J2*x2*x62 + x2*x91 - x2*x94 - x64*(J1 + x79) - x69*x87 - x72*x87 + x73*x87 + x77*x87 + x78*x87 - x82*(x2*x30 + x80 - x81) + x85*(-c1*x48 - x48*x63 - x63*x83 - x83*x84) + x93*(c2*x8 + 2*eps*x67 + x1 + x18*x2 + x2*x42 + 2*x7*x92),
        -x50*x82 + x62*(-J1 + J2) - x64*(delta + x95) - x69*x96 - x72*x96 + x73*x96 + x77*x96 + x78*x96 + x85*(-c2*x48*x7 - x3*x48 - x3*x83 - x47) + x91 + x93*(c1*x8 + 4*eps*x49 - x17 + x19 + 3*x41 + x43) - x94,
        -x21*x61 + x93*(x12 + x49),
        x93*(c2*x12 + x39 + 2*x97),
        2*v1*x14*(x27*x7 - x27 - x75) - x27*x35*x52,
        2*v1*x14*(-x11 + x31*x7 - x31 - x46 - x74) - x82*(c2*x11 - x3*x31 + x97),
        -b1*k1*x52*x98 + 2*v1*x14*(x7*x99 - x99),
        b2*dphi*k2*x3*x98 + x85*(x100*x7 - x100),
        -J2*ddphi*x101*x14 + c1*x14*x38*x44*x5*x88 + ddphi*x107*x4*x5*x66 + ddphi*x14*x2*x4 - v1*x101*x20*x90 + 2*v1*x107*x51*x66 + 2*v1*x14*(x106*x109 + x109*x40 - x2*x28*x70 + x2*x48*x5*x6 + x5*x80 - x70*x81) - x104*x20*x26 + x107*x24*x38*x44*x66 - x108*x69 - x108*x72 + x14*x24*x38*(-eps*x110*x63 - x102*x18 - x102*x42 - 2*x103*x3 - x110*x79) - x2*x34*x71 - x64*(-x103 - x5*x92) - x82*(-x102*x30 + x102*x32),
        2*dphi*x14*x24*x44 - x22*x37 - x36,
        x16,
        -x60,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -x111*x2,
        -x111 - x25,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        x102*x111 - x104*x24,
        -c2*x24,
        0.0,
        -x112*x60 + x55,
        x59,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -x113*x3 + x24*x53*x56,
        -x111*x112 - x112*x25,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -v1*x24*x3*x56 + x113*x114,
        -x115*x56,
        0.0,
        x116*x60 + x56,
        x57,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        x117*x3 - x58,
        x111*x116 + x116*x25,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        c1*v1*x2*x24*x55 - x114*x117,
        x115*x55,
        0.0,
    )


def reduced_jacobian(m1, m2, a1, a2, c1, c2, I1, I2, b1, b2, h1, h2, kappa1, kappa2):
    """d(REDUCED_NAMES)/d(PHYSICAL_NAMES), row by row."""
    x0 = a2**2 - c2**2
    x1 = a1*m1
    x2 = a2*m2
    x3 = 2*x2
    x4 = c1*m2
    x5 = -2*c2*m2
    return (
        a1**2,
        c1**2 + x0,
        2*x1,
        x3,
        2*x4,
        x5,
        1,
        1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        x0,
        0.0,
        x3,
        0.0,
        x5,
        0.0,
        1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        1,
        1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -a1*c2,
        a2*c1,
        -c2*m1,
        x4,
        x2,
        -x1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        a1,
        -c1,
        m1,
        0.0,
        -m2,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -2*kappa1/h1**3,
        0.0,
        h1**(-2.0),
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        -2*kappa2/h2**3,
        0.0,
        h2**(-2.0),
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        1,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        1,
        0.0,
        0.0,
        0.0,
        0.0,
    )
