"""Controllers: settings and their defaults, command profiles, the proportional design, the RBF networks, the controllers, and the protocol of a user's controller."""
