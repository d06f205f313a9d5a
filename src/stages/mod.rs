//! stages (under construction)
