"""Contact: interfaces and pairs, the contact stiffness matrix, the friction LCP, recovery.

Builds on ``contactlcp.fem`` (the basic system) and ``contactlcp.lcp`` (the solver).
"""

from contactlcp.contact.formulation import ContactLCP, contact_lcp
from contactlcp.contact.interface import Interface
from contactlcp.contact.pairs import Pairs, build_pairs
from contactlcp.contact.recovery import Event, Mechanism, PairTable, events, mechanism, recover
from contactlcp.contact.stiffness import BasicSystem, basic_system, link_operator

__all__ = ["Interface", "Pairs", "build_pairs", "BasicSystem", "basic_system",
           "link_operator", "ContactLCP", "contact_lcp", "PairTable", "recover", "Event",
           "events", "Mechanism", "mechanism"]
