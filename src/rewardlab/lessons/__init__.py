"""The chapter as runnable material: its examples, activities, experiments and quiz."""
