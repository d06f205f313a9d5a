//! spec (under construction)
