"""Placeholder: see the open issues; this package lands after the equilibrium library."""
